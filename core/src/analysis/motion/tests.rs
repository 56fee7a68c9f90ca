use super::*;
use crate::analysis::psd::welch;
use crate::model::config::{ArrayConfig, InputProfile};
use crate::model::presets;
use crate::sim::simulate;

/// The signs of every channel of `config`'s record.
fn signs_of(config: &ArrayConfig) -> Vec<Option<NotStatic>> {
    let rec = simulate(&config.validate().unwrap());
    rec.series()
        .map(|(name, y)| {
            let psd = welch(y, None).unwrap();
            check(name, y, &psd, crate::analysis::spikes::difference_scale(y))
        })
        .collect()
}

/// The white-noise standard deviation ND·√(f_s/2) of `config`'s gyros: ND = √2·ARW.
fn white_std(config: &ArrayConfig, arw_deg_rt_h: f64) -> f64 {
    let nd = crate::units::noise_density_from_arw(crate::units::arw_to_internal(arw_deg_rt_h));
    nd * libm::sqrt(config.sample_rate_hz / 2.0)
}

#[test]
fn the_paper_s_static_arrays_look_static() {
    // Table 1 (an hour at 10 Hz, RRW 600 °/h/√h) and the experiment (half an hour at
    // 200 Hz with Table 5's large drift), the two static records the paper simulates.
    for config in [presets::table1(0.0), presets::experiment()] {
        for s in signs_of(&config) {
            assert!(s.is_none(), "{s:?}");
        }
    }
}

#[test]
fn a_periodic_rate_is_found_with_its_frequency_and_amplitude() {
    // Twenty times the white noise's standard deviation: the spread (about 14 times the
    // noise) stays below its limit, so only the line gives the record away. Slow beside the
    // sampling (0.3 Hz at 10 Hz), so it moves consecutive samples by 3.8 σ_w at most.
    let mut config = presets::table1(0.0);
    config.gyros = 2;
    config.duration_s = 600.0;
    let white = white_std(&config, 0.0833);
    let amplitude = 20.0 * white;
    config.input = InputProfile::Sine {
        amplitude_deg_s: amplitude,
        frequency_hz: 0.3,
        phase_deg: 0.0,
        offset_deg_s: 0.0,
    };
    for s in signs_of(&config) {
        let s = s.expect("a sine of 20 σ_w is not static");
        assert!(
            s.statement.contains("does not look static"),
            "{}",
            s.statement
        );
        let [MotionSign::Periodic {
            freq_hz,
            amplitude_deg_s,
            white_std_deg_s,
        }] = s.signs[..]
        else {
            panic!("{:?}", s.signs);
        };
        // Within one Welch bin (f_s/256) of the input, its amplitude within 5 %.
        assert!((freq_hz - 0.3).abs() <= 10.0 / 256.0, "{freq_hz}");
        assert!(
            (amplitude_deg_s / amplitude - 1.0).abs() < 0.05,
            "{amplitude_deg_s}"
        );
        // The sine's differences widen the noise's estimate somewhat, never below it.
        assert!(
            white_std_deg_s >= 0.95 * white && white_std_deg_s < 3.0 * white,
            "{white_std_deg_s}"
        );
    }
}

#[test]
fn a_turn_is_found_by_its_spread() {
    // A 5 °/s turn from half-way: a rate standard deviation of 2.5 °/s against a white noise
    // of 0.0044 °/s, and no line.
    let mut config = presets::table1(0.0);
    config.gyros = 2;
    config.duration_s = 600.0;
    config.input = InputProfile::Step {
        rate_deg_s: 5.0,
        at_s: 300.0,
    };
    let white = white_std(&config, 0.0833);
    for s in signs_of(&config) {
        let s = s.expect("a turn is not static");
        let [MotionSign::Spread {
            std_deg_s,
            white_std_deg_s,
        }] = s.signs[..]
        else {
            panic!("{:?}", s.signs);
        };
        assert!((std_deg_s / 2.5 - 1.0).abs() < 0.01, "{std_deg_s}");
        assert!(
            (white_std_deg_s / white - 1.0).abs() < 0.05,
            "{white_std_deg_s}"
        );
        assert!(s.statement.contains("spreads"), "{}", s.statement);
    }
}
