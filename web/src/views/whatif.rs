//! The what-if panel: for a config moved by the page's sliders, Figure 11 of its
//! steady-state filter (the doubling solver's gain, without the iteration that Figure 2
//! traces), the theory's RF curve of the array's ρ beside uncorrelated gyros, and the
//! headline numbers, all without simulating.

use gyroarray::model::config::Correlation;
use gyroarray::model::{rho_range, ArrayModel};
use gyroarray::{format, fusion};
use serde::Serialize;

use super::{figures, Charts, Figure4View};

/// The smallest largest-N of the what-if RF chart.
const RF_CHART_MIN_N: usize = 16;

/// N's slider stops at 16 gyros, where a step still takes well under 50 ms
/// (tests/bench/whatif.mjs); its box takes up to section 1's limit, at a few hundred ms a step
/// beyond 30 gyros.
const SLIDER_MAX_GYROS: f64 = 16.0;

/// How far inside the positive-definite range of ρ its slider stops.
const RHO_SLIDER_MARGIN: f64 = 1e-3;

/// A what-if slider: the section-1 field it moves, its label and its track.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Slider {
    /// The field's `data-key`.
    pub key: &'static str,
    /// The label.
    pub label: &'static str,
    /// The track's ends, in the field's unit.
    pub min: f64,
    /// See `min`.
    pub max: f64,
    /// The step of a linear track; `None`: a logarithmic track.
    pub step: Option<f64>,
}

/// The what-if sliders for an array of `gyros` (section 1's N; `None` when it is not a
/// whole number of at least 2): ρ's track stops a step inside the positive-definite range
/// of that N ([`rho_range`]).
pub fn what_if_sliders(gyros: Option<usize>) -> Vec<Slider> {
    let lower = gyros
        .filter(|&n| n >= 2)
        .map_or(-1.0, |n| rho_range(n).lower);
    let rho_min = ((lower + RHO_SLIDER_MARGIN) * 1000.0).ceil() / 1000.0;
    let slider = |key, label, min, max, step| Slider {
        key,
        label,
        min,
        max,
        step,
    };
    vec![
        slider("gyros", "gyros N", 1.0, SLIDER_MAX_GYROS, Some(1.0)),
        slider(
            "rrw_correlation",
            "RRW correlation ρ",
            rho_min.max(-0.99),
            0.99,
            Some(0.001),
        ),
        slider("arw_deg_rt_h", "ARW (°/√h)", 0.01, 10.0, None),
        slider("rrw_deg_h_rt_h", "RRW (°/h/√h)", 1.0, 10_000.0, None),
        slider(
            "filter.sqrt_q_omega_deg_h_rt_s",
            "√q_ω (°/h/√s)",
            10.0,
            1e6,
            None,
        ),
    ]
}

/// Headline numbers of a what-if step, each from the core.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WhatIfNumbers {
    /// Gyros N.
    pub gyros: usize,
    /// The RRW correlation, when it is one constant ρ.
    pub rho: Option<f64>,
    /// How many uncorrelated gyros the array is worth for drift, RF².
    pub equivalent_uncorrelated: f64,
    /// The steady filter: its RF (eq. 27 for constant ρ), bandwidth, DC gain and RRW.
    #[serde(flatten)]
    pub steady: fusion::SteadySummary,
    /// The same in words, for the panel.
    pub text: String,
}

/// Everything the what-if panel redraws on a step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WhatIfView {
    /// Figure 11 for the config's filter.
    pub charts: Charts,
    /// RF against N for the array's ρ and for ρ = 0 (constant ρ only).
    pub rf_chart: Option<Figure4View>,
    /// The headline numbers.
    pub numbers: WhatIfNumbers,
    /// The RF chart's caption.
    pub rf_caption: String,
}

/// The what-if view of `model`.
///
/// # Errors
/// The filter's gain or frequency response could not be computed.
pub fn what_if(model: &ArrayModel) -> Result<WhatIfView, String> {
    let report = fusion::steady_summary(model).map_err(|e| e.to_string())?;
    let n = model.gyros();
    let mut charts = Charts::default();
    figures::response(
        &mut charts,
        n,
        model.period_s(),
        &report.gain,
        report.bandwidth_hz,
    )?;
    let rho = match &model.config().rrw_correlation {
        Correlation::Constant(r) if n > 1 => Some(*r),
        _ => None,
    };
    let n_max = n.max(RF_CHART_MIN_N) as f64;
    let rhos = |r: f64| if r == 0.0 { vec![0.0] } else { vec![r, 0.0] };
    let rf_chart = rho.map(|r| figures::figure4(&rhos(r), n_max));
    let rf_chart = rf_chart.transpose().map_err(|e| e.to_string())?;
    let rf = report.rf;
    let bandwidth = match report.bandwidth_hz {
        Some(b) => format!("{} Hz", format::sig(b, 3)),
        None if report.dc_gain <= core::f64::consts::FRAC_1_SQRT_2 => {
            "none (the DC gain itself is below −3 dB: raise √q_ω)".to_string()
        }
        None => "above Nyquist".to_string(),
    };
    let gyros = format::count(n, "gyro", "gyros");
    let text = format!(
        "{gyros}: drift reduction factor {} (theory), worth {} uncorrelated gyros; \
         virtual gyro RRW {} °/h/√h; −3 dB bandwidth {bandwidth}; DC gain {}.",
        format::sig(rf, 4),
        format::sig(rf * rf, 3),
        format::sig(report.rrw_vg_deg_h_rt_h, 4),
        format::sig(report.dc_gain, 4),
    );
    let rf_caption = match rho {
        None => "Drift reduction factor against N (eq. 27) for uncorrelated gyros: section 1 gives ρ as a matrix, which no single curve shows.".to_string(),
        Some(r) => format!(
            "Drift reduction factor against N (eq. 27) for section 1's ρ = {r}{}; the array has {gyros}.",
            if r == 0.0 { "" } else { " and for uncorrelated gyros (ρ = 0)" }
        ),
    };
    Ok(WhatIfView {
        charts,
        rf_chart,
        rf_caption,
        numbers: WhatIfNumbers {
            gyros: n,
            rho,
            equivalent_uncorrelated: rf * rf,
            steady: report,
            text,
        },
    })
}
