//! Each tool's file as the tool reads it (YAML, Python, MATLAB), with every value's unit,
//! formula and standard error in a comment.

use core::fmt::Write;

use super::*;

/// `x` in scientific notation with a signed two-digit exponent (`1.234568e-04`), which
/// YAML 1.1 (PyYAML), Python and MATLAB all read as a number.
pub fn sci(x: f64) -> String {
    let s = format!("{x:.6e}");
    let (m, e) = s.split_once('e').expect("exponent");
    let e: i32 = e.parse().expect("integer exponent");
    format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

fn value_comment(f: &Field) -> String {
    match &f.value {
        Some(v) => match v.std_err {
            Some(e) => format!(
                "[{}] {}; ± {} (one standard error)",
                v.unit,
                f.formula,
                sci(e)
            ),
            None => format!("[{}] {}", v.unit, f.formula),
        },
        None => String::new(),
    }
}

/// The file `tool` reads, from `p`.
pub fn file(p: &Passport, tool: Tool) -> String {
    let t = p.tool(tool);
    let c = if tool == Tool::Matlab { "%" } else { "#" };
    let mut out = String::new();
    let _ = writeln!(out, "{c} {} written by gyroarray", tool.label());
    let _ = writeln!(out, "{c} terms {}", p.origin);
    for s in &p.sensors {
        let _ = writeln!(out, "{c} {}: {}", s.sensor.label(), s.channel);
    }
    if let Some(f) = p.rate_hz {
        let _ = writeln!(
            out,
            "{c} for a filter at {} Hz",
            crate::format::number(f, 6)
        );
    }
    for caveat in &p.caveats {
        let _ = writeln!(out, "{c} note: {caveat}");
    }
    let absent = |out: &mut String, f: &Field| {
        let _ = writeln!(
            out,
            "{c} {}: not written ({})",
            f.name,
            f.note.as_deref().unwrap_or("not available")
        );
    };
    match tool {
        Tool::Kalibr | Tool::Vins => {
            for f in &t.fields {
                match &f.value {
                    Some(v) if f.name == "update_rate" => {
                        let _ = writeln!(out, "rostopic: /imu0/data");
                        let _ = writeln!(out, "update_rate: {:.1}   # [Hz]", v.value);
                    }
                    Some(v) => {
                        let _ =
                            writeln!(out, "{}: {}   # {}", f.name, sci(v.value), value_comment(f));
                    }
                    None => absent(&mut out, f),
                }
            }
        }
        Tool::Matlab => {
            for (var, ctor, prefix) in [
                ("gyro", "gyroparams", "gyroparams."),
                ("accel", "accelparams", "accelparams."),
            ] {
                let args: Vec<String> = t
                    .fields
                    .iter()
                    .filter(|f| f.name.starts_with(prefix))
                    .filter_map(|f| {
                        let key = &f.name[prefix.len()..];
                        match &f.value {
                            Some(v) => Some(format!("'{key}', {}", sci(v.value))),
                            None => {
                                absent(&mut out, f);
                                None
                            }
                        }
                    })
                    .collect();
                for f in t
                    .fields
                    .iter()
                    .filter(|f| f.name.starts_with(prefix) && f.value.is_some())
                {
                    let _ = writeln!(out, "% {}: {}", f.name, value_comment(f));
                }
                if !args.is_empty() {
                    let _ = writeln!(out, "{var} = {ctor}({});", args.join(", "));
                }
            }
        }
        Tool::GnssInsSim => {
            let _ = writeln!(out, "import numpy as np");
            let _ = writeln!(out, "imu_err = {{");
            for f in &t.fields {
                match &f.value {
                    Some(v) => {
                        let x = sci(v.value);
                        let _ = writeln!(
                            out,
                            "    '{}': np.array([{x}, {x}, {x}]),  # {}",
                            f.name,
                            value_comment(f)
                        );
                        if let Some(n) = &f.note {
                            let _ = writeln!(out, "    # {}: {n}", f.name);
                        }
                    }
                    None => absent(&mut out, f),
                }
            }
            let _ = writeln!(out, "}}");
        }
        Tool::RosCov => {
            let _ = writeln!(
                out,
                "# row-major 3×3 about x, y, z (the same term on each axis)"
            );
            for f in &t.fields {
                match &f.value {
                    Some(v) => {
                        let (d, z) = (sci(v.value), "0.0");
                        let _ = writeln!(
                            out,
                            "{}: [{d}, {z}, {z}, {z}, {d}, {z}, {z}, {z}, {d}]   # {}",
                            f.name,
                            value_comment(f)
                        );
                    }
                    None => absent(&mut out, f),
                }
            }
        }
    }
    out
}
