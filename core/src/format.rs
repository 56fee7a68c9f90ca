//! Numbers and tables as people read them: one formatter for the CLI's text and the page's
//! tables. A measured value is shown with its standard error, rounded to the error's second
//! significant digit ([`value_se`], as in the paper's tables); a value without one gets a fixed
//! number of significant digits ([`sig`]). Tables are [`Table`]s, rendered as aligned text or CSV.

mod action;
mod table;

pub use action::{Action, Surface};
pub(crate) use table::Verdict;
pub use table::{Cell, Table, MARKS};

/// One CSV line: fields joined by commas, a field with a comma, quote, line break or
/// [`Action`] quoted (RFC 4180); the CSV downloads of tables and charts.
pub fn csv_row<S: AsRef<str>>(out: &mut String, fields: impl IntoIterator<Item = S>) {
    let quoted: Vec<String> = fields
        .into_iter()
        .map(|f| {
            let f = f.as_ref();
            if f.contains([',', '"', '\n', action::OPEN]) {
                format!("\"{}\"", f.replace('"', "\"\""))
            } else {
                f.to_string()
            }
        })
        .collect();
    out.push_str(&quoted.join(","));
    out.push('\n');
}

/// A number's CSV field, unrounded (Rust's shortest round-trip form): empty when missing
/// or not finite.
pub fn csv_number(v: Option<&f64>) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(String::new, f64::to_string)
}

/// `n` and the word for that many: `count(1, "sample", "samples")` is "1 sample", any other
/// `n` takes the plural.
///
/// ```
/// use gyroarray::format::count;
/// assert_eq!(count(1, "gap-free stretch", "gap-free stretches"), "1 gap-free stretch");
/// assert_eq!(count(0, "row", "rows"), "0 rows");
/// ```
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `x` with `digits` significant digits (fixed notation), "—" if not finite. A value that
/// rounds up to the next power of ten keeps `digits` digits ("0.0100", not "0.01000").
///
/// ```
/// use gyroarray::format::sig;
/// assert_eq!(sig(0.012345, 3), "0.0123");
/// assert_eq!(sig(0.0099999, 3), "0.0100");
/// assert_eq!(sig(-9.99996, 4), "-10.00");
/// assert_eq!(sig(999.96, 4), "1000");
/// ```
pub fn sig(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = libm::floor(libm::log10(x.abs())) as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let text = format!("{x:.decimals$}");
    let rounded: f64 = text.parse().unwrap_or(x);
    if decimals > 0 && libm::floor(libm::log10(rounded.abs())) as i32 > magnitude {
        let decimals = decimals - 1;
        return format!("{x:.decimals$}");
    }
    text
}

/// `x` as a table shows a number without a standard error: a whole number below 10¹⁵ in
/// full with thousands separators ("36,000"); otherwise `digits` significant digits, in
/// e-notation outside 10⁻³ ≤ |x| < 10⁶ ("6.966e-4"); "—" if not finite.
///
/// ```
/// use gyroarray::format::number;
/// assert_eq!(number(36_000.0, 4), "36,000");
/// assert_eq!(number(2.8284271, 4), "2.828");
/// assert_eq!(number(6.9661e-4, 4), "6.966e-4");
/// assert_eq!(number(-27_904.3, 4), "-27904");
/// assert_eq!(number(-27_904_300.3, 4), "-2.790e7");
/// ```
pub fn number(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let a = x.abs();
    if x.fract() == 0.0 && a < 1e15 {
        return thousands(x);
    }
    if (1e-3..1e6).contains(&a) {
        sig(x, digits)
    } else {
        sci(x, digits)
    }
}

/// A −3 dB bandwidth: "40.3 Hz", or "above Nyquist" for `None` or a value that is not finite.
pub fn bandwidth(hz: Option<f64>) -> String {
    hz.filter(|b| b.is_finite())
        .map_or("above Nyquist".into(), |b| format!("{} Hz", sig(b, 3)))
}

/// `x` in e-notation with `digits` significant digits ("6.966e-4", "2.790e4"), "—" if not
/// finite.
pub fn sci(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let d = (digits - 1).max(0) as usize;
    format!("{x:.d$e}")
}

/// The numbers of one table column in one notation: each as [`number`] writes it, unless
/// that mixes e-notation with fixed notation, when every one (whole numbers too) is written
/// by [`sci`], so a column never shows "6.966e-4" beside "27904".
///
/// ```
/// use gyroarray::format::column;
/// assert_eq!(column(&[2.8284, 36_000.0], 4), ["2.828", "36,000"]);
/// assert_eq!(column(&[6.9661e-4, 27_904.3, 0.0], 4), ["6.966e-4", "2.790e4", "0"]);
/// ```
pub fn column(xs: &[f64], digits: i32) -> Vec<String> {
    let each: Vec<String> = xs.iter().map(|&x| number(x, digits)).collect();
    let is_sci = |t: &String| t.contains('e');
    if each.iter().any(is_sci) && !each.iter().all(|t| is_sci(t) || t == "0" || t == "—") {
        xs.iter()
            .map(|&x| if x == 0.0 { "0".into() } else { sci(x, digits) })
            .collect()
    } else {
        each
    }
}

/// A whole number with a comma every three digits.
fn thousands(x: f64) -> String {
    let digits = format!("{:.0}", x.abs());
    let mut out = String::with_capacity(digits.len() + digits.len() / 3 + 1);
    if x < 0.0 {
        out.push('-');
    }
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// "value ± std_err" with the significant figures set by the standard error, as in the
/// paper's tables: the error to two significant digits and the value rounded at the same
/// place ("213.3 ± 3.3", "27 900 ± 310" is written "27900 ± 310", a value smaller than its
/// error "0 ± 10"); [`sig`] of the value alone with `digits` significant digits when the error
/// is not a positive finite number.
///
/// ```
/// use gyroarray::format::value_se;
/// assert_eq!(value_se(213.304, 3.31, 3), "213.3 ± 3.3");
/// assert_eq!(value_se(0.083_44, 0.000_19, 3), "0.08344 ± 0.00019");
/// assert_eq!(value_se(27_904.3, 312.0, 3), "27900 ± 310");
/// assert_eq!(value_se(21.04, 10.3, 3), "21 ± 10");
/// assert_eq!(value_se(0.175_78, 10.0, 3), "0 ± 10");
/// assert_eq!(value_se(-0.000_4, 0.012, 3), "0.000 ± 0.012");
/// assert_eq!(value_se(2.0, f64::NAN, 3), "2.00");
/// ```
///
/// Outside 10⁻³ ≤ |x| < 10⁶, x the larger of the value and its error, both share x's power
/// of ten, in the e-notation of [`number`].
///
/// ```
/// use gyroarray::format::value_se;
/// assert_eq!(value_se(1.16e-10, 1.4e-10, 3), "(1.2 ± 1.4)e-10");
/// assert_eq!(value_se(3.1e7, 2.5e6, 3), "(3.10 ± 0.25)e7");
/// assert_eq!(value_se(107_116.0, 721_153.0, 3), "110000 ± 720000");
/// ```
pub fn value_se(value: f64, std_err: f64, digits: i32) -> String {
    if !(std_err.is_finite() && std_err > 0.0) {
        return sig(value, digits);
    }
    let larger = value.abs().max(std_err);
    if !(1e-3..1e6).contains(&larger) {
        let power = libm::floor(libm::log10(larger)) as i32;
        let scale = 10f64.powi(power);
        return format!(
            "({})e{power}",
            value_se(value / scale, std_err / scale, digits)
        );
    }
    // The place of the error's second significant digit, after rounding the error there
    // (0.0996 rounds to 0.10, whose second digit is one place further left).
    let mut place = libm::floor(libm::log10(std_err)) as i32 - 1;
    if round_at(std_err, place) >= 10f64.powi(place + 2) {
        place += 1;
    }
    if place < 0 {
        let decimals = (-place) as usize;
        let v = format!("{value:.decimals$}");
        // A small negative value rounded to zero prints without its sign.
        let v = match v.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
            _ => v,
        };
        format!("{v} ± {std_err:.decimals$}")
    } else {
        let (v, e) = (round_at(value, place), round_at(std_err, place));
        // −0 (a small negative value rounded away) prints as 0.
        format!("{:.0} ± {e:.0}", if v == 0.0 { 0.0 } else { v })
    }
}

/// A duration in milliseconds as people read it: "850 ms" below a second, else "1.2 s".
///
/// ```
/// use gyroarray::format::duration;
/// assert_eq!(duration(849.6), "850 ms");
/// assert_eq!(duration(1234.0), "1.2 s");
/// ```
pub fn duration(ms: f64) -> String {
    if ms < 999.5 {
        format!("{ms:.0} ms")
    } else {
        format!("{:.1} s", ms / 1000.0)
    }
}

/// A file's reading, CLI and page: `read` of `total` bytes in `elapsed_s` s, rate, time left.
pub fn progress(read: u64, total: u64, elapsed_s: f64) -> String {
    const MB: f64 = 1e6;
    let rate = read as f64 / elapsed_s.max(1e-9);
    let left = total.saturating_sub(read) as f64 / rate.max(1.0);
    format!(
        "reading: {:.0} of {:.0} MB ({:.0} %), {:.0} MB/s, {:.0} s left",
        read as f64 / MB,
        total as f64 / MB,
        100.0 * read as f64 / (total.max(1) as f64),
        rate / MB,
        left
    )
}

/// `x` rounded to a multiple of 10^`place`.
fn round_at(x: f64, place: i32) -> f64 {
    let unit = 10f64.powi(place);
    libm::round(x / unit) * unit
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The share read, the rate so far and the time the rest takes at that rate.
    #[test]
    fn progress_says_bytes_rate_and_time_left() {
        let (read, total, secs) = (300_000_000u64, 1_200_000_000u64, 4.0);
        let line = progress(read, total, secs);
        let rate = read as f64 / secs;
        let want = format!(
            "reading: {} of {} MB ({} %), {} MB/s, {} s left",
            read / 1_000_000,
            total / 1_000_000,
            100 * read / total,
            rate / 1e6,
            (total - read) as f64 / rate
        );
        assert_eq!(line, want);
    }

    #[test]
    fn columns_align_and_unicode_counts_as_one() {
        let mut t = Table::new(&["ρ", "ARW °/√h"]);
        t.row(vec![Cell::text("−0.142"), Cell::text("0.03")]);
        let s = t.text();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "ρ       ARW °/√h");
        assert_eq!(lines[2], "−0.142      0.03");
        assert_eq!(lines[1].chars().count(), lines[0].chars().count());
    }

    #[test]
    fn a_table_as_csv_has_the_headings_fields_in_every_row() {
        let v = |value, std_err, basis| crate::analysis::measure::Value {
            value,
            std_err,
            basis,
        };
        use crate::analysis::measure::Basis;
        let mut t = Table::new(&["output", "ARW, °/√h", "RF"]).captioned("not in the CSV");
        t.row(vec![
            Cell::text("gyro \"a\""),
            Cell::measured(&v(0.125, 0.0125, Basis::Readout)),
            Cell::missing(),
        ]);
        t.row(vec![Cell::text("mean"), Cell::missing(), Cell::number(2.5)]);
        assert_eq!(t.rows[0][1].text, "0.125 ± 0.013 (r)");
        assert_eq!(
            t.csv(),
            "output,\"ARW, °/√h\",\"ARW, °/√h std. error\",RF\n\
             \"gyro \"\"a\"\"\",0.125,0.0125,\n\
             mean,,,2.5\n"
        );
        let text = t.text();
        assert!(text.starts_with("not in the CSV\noutput"), "{text}");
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
        assert_eq!(value_se(213.304, 3.31, 3), "213.3 ± 3.3");
        // Without a usable error, the value alone.
        assert_eq!(value_se(213.304, 0.0, 3), "213");
        assert_eq!(value_se(213.304, f64::NAN, 4), "213.3");
        assert_eq!(number(1_234_567.0, 4), "1,234,567");
        assert_eq!(number(-1000.0, 4), "-1,000");
        assert_eq!(number(999.0, 4), "999");
        assert_eq!(number(0.0, 4), "0");
        assert_eq!(number(1.5e7 + 0.5, 4), "1.500e7");
        assert_eq!(number(f64::NAN, 4), "—");
    }
}
