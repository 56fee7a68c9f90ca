//! The passport's tables, for the CLI and the page: its terms in every unit, and the tools'
//! fields computed from them.

use super::{Num, Passport};
use crate::format::{Cell, Table};

/// A number of the passport: "value ± standard error" where it has one.
fn num_cell(n: Option<&Num>) -> Cell {
    match n {
        Some(Num {
            value,
            std_err: Some(se),
            ..
        }) => Cell::estimate(*value, *se),
        Some(n) => Cell::number(n.value),
        None => Cell::missing(),
    }
}

fn unit_cell(n: Option<&Num>) -> Cell {
    n.map_or_else(Cell::missing, |n| Cell::text(n.unit))
}

/// Table "passport": a row per sensor and term.
pub fn terms(p: &Passport) -> Table {
    let rate = |f: Option<f64>| {
        f.map_or_else(
            || "no rate".into(),
            |f| format!("{} Hz", crate::format::number(f, 6)),
        )
    };
    let mut t = Table::new(&[
        "term".to_string(),
        "IEEE 952".into(),
        "IEEE 952 unit".into(),
        "SI".into(),
        "SI unit".into(),
        format!("σ per sample at the log's rate ({})", rate(p.log_rate_hz)),
        format!("σ per sample at the filter's rate ({})", rate(p.rate_hz)),
        "per-sample unit".into(),
        "per sample".into(),
    ])
    .captioned(format!(
        "Noise passport: terms {}. Each term with one standard error where it was estimated.",
        p.origin
    ));
    for s in &p.sensors {
        // `gyro w_RS_S_x`, but `ADIS16448 gyro` alone where the channel names the sensor.
        let what = if s.channel.contains(s.sensor.label()) {
            s.channel.clone()
        } else {
            format!("{} {}", s.sensor.label(), s.channel)
        };
        for e in &s.terms {
            let sample = e.per_sample_log.as_ref().or(e.per_sample_rate.as_ref());
            t.row(vec![
                Cell::text(format!("{what}: {} {}", e.symbol, e.name)),
                num_cell(Some(&e.ieee)),
                unit_cell(Some(&e.ieee)),
                num_cell(Some(&e.si)),
                unit_cell(Some(&e.si)),
                num_cell(e.per_sample_log.as_ref()),
                num_cell(e.per_sample_rate.as_ref()),
                unit_cell(sample),
                Cell::text(e.per_sample_formula),
            ]);
        }
    }
    t
}

/// Table "passport-tools": a row per tool and field.
pub fn tools(p: &Passport) -> Table {
    let mut t = Table::new(&[
        "field",
        "tool",
        "value",
        "unit",
        "from our terms",
        "note",
        "file",
    ])
    .captioned("Tool fields: each from the terms above by the formula given.");
    for tf in &p.tools {
        for f in &tf.fields {
            t.row(vec![
                Cell::text(f.name),
                Cell::text(tf.tool.label()),
                num_cell(f.value.as_ref()),
                unit_cell(f.value.as_ref()),
                Cell::text(f.formula),
                Cell::text(f.note.clone().unwrap_or_default()),
                Cell::text(tf.file_name),
            ]);
        }
    }
    t
}
