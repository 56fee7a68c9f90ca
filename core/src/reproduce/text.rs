//! Plain-text tables for the CLI: aligned columns, first column left-aligned, the others
//! right-aligned, a rule under the header.

use super::{Basis, Value};

/// An aligned text table.
pub(crate) struct TextTable {
    rows: Vec<Vec<String>>,
}

impl TextTable {
    /// A table with this header row.
    pub(crate) fn new<S: AsRef<str>>(header: &[S]) -> TextTable {
        TextTable {
            rows: vec![header.iter().map(|s| s.as_ref().to_string()).collect()],
        }
    }

    /// Appends a row (missing cells are blank).
    pub(crate) fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// Renders the table, each line ending in a newline.
    pub(crate) fn render(&self) -> String {
        let cols = self.rows.iter().map(Vec::len).max().unwrap_or(0);
        let width = |c: usize| {
            self.rows
                .iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..cols).map(width).collect();
        let mut out = String::new();
        for (i, row) in self.rows.iter().enumerate() {
            let mut line = String::new();
            for (c, w) in widths.iter().enumerate() {
                let cell = row.get(c).map_or("", String::as_str);
                let pad = w - cell.chars().count();
                if c == 0 {
                    line.push_str(cell);
                    line.push_str(&" ".repeat(pad));
                } else {
                    line.push_str("  ");
                    line.push_str(&" ".repeat(pad));
                    line.push_str(cell);
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
            if i == 0 {
                let total = widths.iter().sum::<usize>() + 2 * cols.saturating_sub(1);
                out.push_str(&"-".repeat(total));
                out.push('\n');
            }
        }
        out
    }
}

/// `x` with `digits` significant digits (fixed notation), "—" if not finite.
pub(crate) fn sig(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = libm::floor(libm::log10(x.abs())) as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// "value ± std_err" with the value rounded to the standard error's second significant
/// digit (at least `digits` significant digits), and "(r)" for a paper read-out.
pub(crate) fn value_pm(v: &Value, digits: i32) -> String {
    let mark = match v.basis {
        Basis::Readout => " (r)",
        Basis::Mixed => " (m)",
        _ => "",
    };
    if !(v.std_err.is_finite() && v.std_err > 0.0) {
        return format!("{}{mark}", sig(v.value, digits));
    }
    let err_mag = libm::floor(libm::log10(v.std_err)) as i32;
    let decimals = (1 - err_mag).max(0);
    let val_mag = libm::floor(libm::log10(v.value.abs().max(f64::MIN_POSITIVE))) as i32;
    let decimals = decimals.max(digits - 1 - val_mag).max(0) as usize;
    format!("{:.d$} ± {:.d$}{mark}", v.value, v.std_err, d = decimals)
}

/// [`value_pm`] of an optional value, "—" when absent.
pub(crate) fn opt_pm(v: Option<&Value>, digits: i32) -> String {
    v.map_or_else(|| "—".into(), |v| value_pm(v, digits))
}

/// Line width of the prose around the tables.
pub(crate) const WIDTH: usize = 100;

/// `text` word-wrapped at [`WIDTH`] characters, each line ending in a newline.
pub(crate) fn wrap(text: &str) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > WIDTH {
            out.push_str(&line);
            out.push('\n');
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// The legend shared by the tables with measured values.
pub(crate) const LEGEND: &str = "ours: value ± one standard error; ARW and RRW from the weighted \
least-squares Allan fit, (r) = the paper's slope read-out where the fit does not resolve the \
term, (m) = mixed; bias drift = Allan minimum (octave τ grid)";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_align_and_unicode_counts_as_one() {
        let mut t = TextTable::new(&["ρ", "ARW °/√h"]);
        t.row(vec!["−0.142".into(), "0.03".into()]);
        let s = t.render();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "ρ       ARW °/√h");
        assert_eq!(lines[2], "−0.142      0.03");
        assert_eq!(lines[1].chars().count(), lines[0].chars().count());
    }

    #[test]
    fn wrap_keeps_words_and_width() {
        let text = "word ".repeat(60);
        let w = wrap(&text);
        assert!(w.lines().all(|l| l.chars().count() <= WIDTH));
        assert_eq!(w.split_whitespace().count(), 60);
    }

    #[test]
    fn numbers() {
        assert_eq!(sig(195.2674, 4), "195.3");
        assert_eq!(sig(0.011_73, 3), "0.0117");
        let v = Value {
            value: 213.304,
            std_err: 3.31,
            basis: Basis::Fit,
        };
        assert_eq!(value_pm(&v, 3), "213.3 ± 3.3");
        let r = Value {
            basis: Basis::Readout,
            ..v
        };
        assert_eq!(value_pm(&r, 3), "213.3 ± 3.3 (r)");
    }
}
