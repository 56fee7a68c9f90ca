//! Every tool's file as the tool reads it (YAML, Python, MATLAB), from its table
//! ([`Tool::spec`]), with every value's unit, formula and standard error in a comment.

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

/// The number written for `f` (its value, else its placeholder) and its comment.
fn written(f: &Field) -> Option<(f64, String)> {
    let (v, mark) = match (&f.value, &f.placeholder) {
        (Some(v), _) => (v, String::new()),
        (None, Some(p)) => (
            p,
            "PLACEHOLDER, replace it (a typical MEMS sensor's value): ".into(),
        ),
        (None, None) => return None,
    };
    let mut comment = format!("{mark}[{}] {}", v.unit, f.formula);
    if let Some(e) = v.std_err {
        let _ = write!(comment, "; ± {} (one standard error)", sci(e));
    }
    if let Some(n) = &f.note {
        let _ = write!(comment, "; {n}");
    }
    Some((v.value, comment))
}

fn shaped(x: f64, shape: Shape) -> String {
    let (d, z) = (sci(x), "0.0");
    match shape {
        Shape::Scalar => d,
        Shape::Axes => format!("np.array([{d}, {d}, {d}])"),
        Shape::Diagonal => format!("[{d}, {z}, {z}, {z}, {d}, {z}, {z}, {z}, {d}]"),
    }
}

/// The file `tool` reads, from `p`.
pub fn file(p: &Passport, tool: Tool) -> String {
    let spec = tool.spec();
    let t = p.tool(tool);
    let c = if spec.syntax == Syntax::Matlab {
        "%"
    } else {
        "#"
    };
    let mut out = String::new();
    let _ = writeln!(out, "{c} {} written by gyroarray", spec.label);
    if let Some(text) = t.placeholders() {
        let _ = writeln!(out, "{c} {text}");
    }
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
    for line in spec.preamble {
        let _ = writeln!(out, "{line}");
    }
    let keys = spec.keys.iter().zip(&t.fields);
    let absent = |out: &mut String, f: &Field| {
        let why = f.note.as_deref().unwrap_or("not available");
        let _ = writeln!(out, "{c} {}: not written ({why})", f.name);
    };
    match spec.syntax {
        Syntax::Yaml => {
            for (k, f) in keys {
                match written(f) {
                    Some((x, comment)) => {
                        let _ = writeln!(out, "{}: {}   # {comment}", f.name, shaped(x, k.shape));
                    }
                    None => absent(&mut out, f),
                }
            }
        }
        Syntax::PythonDict(name) => {
            let _ = writeln!(out, "{name} = {{");
            for (k, f) in keys {
                match written(f) {
                    Some((x, comment)) => {
                        let _ = writeln!(
                            out,
                            "    '{}': {},  # {comment}",
                            f.name,
                            shaped(x, k.shape)
                        );
                    }
                    None => absent(&mut out, f),
                }
            }
            let _ = writeln!(out, "}}");
        }
        Syntax::Matlab => {
            let mut ctors: Vec<&str> = Vec::new();
            for f in &t.fields {
                let ctor = f.name.split('.').next().unwrap_or(f.name);
                if !ctors.contains(&ctor) {
                    ctors.push(ctor);
                }
            }
            for ctor in ctors {
                let mut args = Vec::new();
                for f in t.fields.iter().filter(|f| f.name.starts_with(ctor)) {
                    let key = &f.name[ctor.len() + 1..];
                    match written(f) {
                        Some((x, comment)) => {
                            let _ = writeln!(out, "% {}: {comment}", f.name);
                            args.push(format!("'{key}', {}", sci(x)));
                        }
                        None => absent(&mut out, f),
                    }
                }
                if !args.is_empty() {
                    let var = ctor.trim_end_matches("params");
                    let _ = writeln!(out, "{var} = {ctor}({});", args.join(", "));
                }
            }
        }
    }
    out
}
