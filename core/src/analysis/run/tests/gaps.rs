//! A record with gaps through `Record::with_gaps` and [`analyse`]: every estimate uses the
//! gap-free stretches, the combiners restart at each, and the notes say so.

use super::super::*;
use super::small;
use crate::analysis::allan::{oadev, TauGrid};
use crate::analysis::psd;
use crate::record::{envelope, Gap, Record, ENVELOPE_BUCKETS};
use crate::sim::simulate;

#[test]
fn a_record_with_gaps_is_analysed_stretch_by_stretch() {
    // 1200 s at 10 Hz: 12 000 samples, of which 500 and 100 are dropped.
    let model = small(-0.1, 3);
    let full = simulate(&model);
    let keep = |c: &Vec<f64>| [&c[..3000], &c[3500..8100], &c[8200..]].concat();
    let rec = Record::new(
        full.sample_rate_hz(),
        full.names().to_vec(),
        full.channels().iter().map(keep).collect(),
    )
    .unwrap()
    .with_gaps(vec![
        Gap {
            at: 3000,
            missing: 500,
        },
        Gap {
            at: 7600,
            missing: 100,
        },
    ])
    .unwrap();
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    assert_eq!(run.record.samples, 11_400);
    for (c, (_, y)) in run.channels.iter().zip(rec.series()) {
        // The channel's curve is the gapped estimator's, whose windows stay inside the
        // stretches of 3000, 4600 and 3800 samples.
        let curve = oadev(y, &TauGrid::Octave).unwrap();
        assert_eq!(c.output.summary.allan, curve);
        assert_eq!(curve.n_terms[0], 2999 + 4599 + 3799);
        assert_eq!(*curve.m.last().unwrap(), 2048);
        let p = psd::welch(y, None).unwrap();
        assert_eq!(c.psd, p);
        assert_eq!(p.segments, 22 + 34 + 28);
    }
    let combined = run.combined.as_ref().unwrap();
    let kalman = combined.kalman.as_ref().unwrap();
    // The virtual gyro on each stretch is the filter's output on that stretch alone.
    let whole = fusion::fuse(&model, FusionMethod::Kalman.combiner(), &rec).unwrap();
    assert_eq!(kalman.envelope, envelope(&whole, ENVELOPE_BUCKETS));
    let mut start = 0;
    for len in [3000, 4600, 3800] {
        let part = Record::new(
            rec.sample_rate_hz(),
            rec.names().to_vec(),
            rec.channels()
                .iter()
                .map(|c| c[start..start + len].to_vec())
                .collect(),
        )
        .unwrap();
        let own = fusion::fuse(&model, FusionMethod::Kalman.combiner(), &part).unwrap();
        assert_eq!(&whole[start..start + len], &own[..]);
        start += len;
    }
    // Its Allan curve keeps the record's gaps.
    assert_eq!(
        kalman.analysis.output.summary.allan.n_terms,
        run.channels[0].output.summary.allan.n_terms
    );
    let note = run
        .notes
        .iter()
        .find(|n| n.starts_with("The record has 2 gaps"))
        .unwrap_or_else(|| panic!("{:?}", run.notes));
    assert!(note.contains("600 samples missing"), "{note}");
    assert!(note.contains(fusion::combine::ACROSS_GAPS), "{note}");
    // A run whose filter is not shown says nothing of a Kalman filter restarting.
    let mut no_kalman = run.combined.clone().unwrap();
    no_kalman.kalman = None;
    let linear = gap_note(&rec, Some(&no_kalman)).unwrap();
    assert!(
        linear.ends_with(&format!("; {}.", fusion::combine::ACROSS_GAPS_LINEAR))
            && !linear.contains("Kalman"),
        "{linear}"
    );
    // Without gaps there is no such note.
    let plain = analyse(&full, ModelChoice::Simulated(&model)).unwrap();
    assert!(
        plain.notes.iter().all(|n| !n.contains("gap")),
        "{:?}",
        plain.notes
    );
}
