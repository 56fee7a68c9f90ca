//! Decimal text to `f64` and `i64` on the common path, with the standard library's answer.
//!
//! Hand-written for speed, not for a different result: a CSV log is millions of fields
//! like `-0.0012345678`, and `str::parse::<f64>` (general grammar, then Eisel–Lemire) cost
//! about 15 % of reading the 1 h EuRoC file in the page's wasm, `str::parse::<i64>` of a 19-digit ns stamp
//! another 3 % in its overflow checks (a 64-bit multiply with overflow is a call to `__multi3` on
//! wasm32). Here a field `[+-]digits[.digits][(e|E)[+-]digits]` with at most 19 digits whose
//! value is m·10^e, m ≤ 2⁵³ and |e| ≤ 22, is m converted exactly and multiplied or divided
//! by the exact 10^|e|: one correctly rounded operation on exact operands, so the correctly
//! rounded value, the one `str::parse` gives (Clinger's fast path, which the standard library
//! takes for these fields too). Every other field goes to `str::parse`. Tested against it.

/// 10^0 … 10^22: the powers of ten an `f64` holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Digits a `u64` accumulates without overflow (10¹⁹ − 1 < 2⁶⁴).
const MAX_DIGITS: usize = 19;

/// `text.parse::<f64>()`, `None` where it is an error.
#[inline]
pub(crate) fn parse_f64(text: &str) -> Option<f64> {
    fast_f64(text.as_bytes()).or_else(|| text.parse().ok())
}

/// `text.parse::<i64>()`, `None` where it is an error.
#[inline]
pub(crate) fn parse_i64(text: &str) -> Option<i64> {
    let b = text.as_bytes();
    let (negative, digits) = sign(b);
    if !digits.is_empty() && digits.len() <= MAX_DIGITS && digits.iter().all(u8::is_ascii_digit) {
        // At most 19 digits: below 10¹⁹ < 2⁶⁴, so no step overflows a u64.
        let v = digits
            .iter()
            .fold(0u64, |v, &d| v * 10 + u64::from(d - b'0'));
        return if negative {
            // −2⁶³ is the one value whose magnitude is above i64::MAX.
            (v <= 1 << 63).then(|| (v as i64).wrapping_neg())
        } else {
            i64::try_from(v).ok()
        };
    }
    text.parse().ok()
}

fn sign(b: &[u8]) -> (bool, &[u8]) {
    match b.first() {
        Some(b'-') => (true, &b[1..]),
        Some(b'+') => (false, &b[1..]),
        _ => (false, b),
    }
}

/// The fast path of the module docs, `None` where it does not apply.
#[inline]
fn fast_f64(b: &[u8]) -> Option<f64> {
    let (negative, rest) = sign(b);
    // Wraps past 19 digits; such a field is then left to `str::parse`.
    let mut m: u64 = 0;
    let mut digits = 0usize;
    let mut i = 0;
    while i < rest.len() && rest[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add(u64::from(rest[i] - b'0'));
        i += 1;
    }
    let int_digits = i;
    digits += int_digits;
    let mut frac_digits = 0usize;
    if i < rest.len() && rest[i] == b'.' {
        i += 1;
        while i < rest.len() && rest[i].is_ascii_digit() {
            m = m.wrapping_mul(10).wrapping_add(u64::from(rest[i] - b'0'));
            i += 1;
            frac_digits += 1;
        }
        digits += frac_digits;
    }
    if digits == 0 || digits > MAX_DIGITS {
        return None;
    }
    let mut exp: i64 = 0;
    if i < rest.len() && (rest[i] == b'e' || rest[i] == b'E') {
        let (neg_exp, e) = sign(&rest[i + 1..]);
        if e.is_empty() || e.len() > 3 || !e.iter().all(u8::is_ascii_digit) {
            return None;
        }
        let e = e.iter().fold(0i64, |v, &d| v * 10 + i64::from(d - b'0'));
        exp = if neg_exp { -e } else { e };
        i = rest.len();
    }
    if i != rest.len() || m > (1u64 << 53) {
        return None;
    }
    let exp = exp - frac_digits as i64;
    let v = m as f64;
    let v = match exp {
        0 => v,
        1..=22 => v * POW10[exp as usize],
        -22..=-1 => v / POW10[(-exp) as usize],
        _ => return None,
    };
    Some(if negative { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn same_as_std(text: &str) {
        let want = text.parse::<f64>().ok().map(f64::to_bits);
        assert_eq!(parse_f64(text).map(f64::to_bits), want, "{text:?}");
        assert_eq!(parse_i64(text), text.parse::<i64>().ok(), "{text:?}");
    }

    #[test]
    fn the_fields_logs_hold_and_the_edges() {
        for t in [
            "0",
            "-0",
            "+0",
            "-0.0",
            "0.1",
            "-0.0012345678",
            "1.403636579758555e9",
            "1e22",
            "1e23",
            "9007199254740992",
            "9007199254740993",
            "9007199254740993.0",
            "1e-22",
            "1.5e-22",
            "123456789012345678",
            "1234567890123456789",
            "12345678901234567890",
            "-9223372036854775808",
            "-9223372036854775809",
            "9223372036854775807",
            "9223372036854775808",
            "9999999999999999999",
            "-9999999999999999999",
            "1403636579758555392",
            ".5",
            "5.",
            "-.5",
            "+.5e1",
            ".",
            "-",
            "+",
            "",
            "e5",
            "1e",
            "1e+",
            "1e-5",
            "1E5",
            "1.e3",
            "0x10",
            "1_0",
            " 1",
            "1 ",
            "inf",
            "-inf",
            "NaN",
            "nan",
            "infinity",
            "1e400",
            "1e-400",
            "00000000000000000000001",
            "0.00000000000000000001",
            "1.7976931348623157e308",
            "4.9e-324",
            "2.2250738585072014e-308",
            "١٢",
            "1e0001",
            "--1",
            "+-1",
        ] {
            same_as_std(t);
        }
    }

    proptest! {
        #[test]
        fn decimals_parse_as_std_parses_them(
            sign in prop::sample::select(vec!["", "-", "+"]),
            int in "[0-9]{0,12}",
            frac in prop::option::of("[0-9]{0,12}"),
            exp in prop::option::of(-30i32..30),
        ) {
            let mut t = format!("{sign}{int}");
            if let Some(f) = frac {
                t.push('.');
                t.push_str(&f);
            }
            if let Some(e) = exp {
                t.push_str(&format!("e{e}"));
            }
            same_as_std(&t);
        }

        #[test]
        fn any_float_printed_reads_back_as_std_reads_it(v in any::<f64>(), digits in 1usize..18) {
            same_as_std(&format!("{v}"));
            same_as_std(&format!("{v:.digits$}"));
            same_as_std(&format!("{v:e}"));
            same_as_std(&format!("{:.*e}", digits, v));
        }
    }
}
