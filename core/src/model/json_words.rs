//! What the JSON reader says, in plain words: "must be a whole number ≥ 0, not the text
//! "abc" (line 1, column 14)" instead of serde's "invalid type: string "abc", expected usize
//! at line 1 column 14".
//!
//! serde's messages have a fixed shape (`invalid type: {unexpected}, expected {expected}`,
//! `missing field `x``, …; see serde's `de::Error` defaults) and serde_json adds the place
//! (` at line L column C`) and its own syntax messages. A message of another shape (a
//! deserializer's own words, already plain) is kept as it is.

/// `message` (serde_json's Display of an error) in plain words, with its line and column.
pub(crate) fn plain(message: &str) -> String {
    let (what, place) = split_place(message);
    let words = data_words(what)
        .or_else(|| syntax_words(what))
        .unwrap_or_else(|| what.to_string());
    match place {
        Some((line, column)) => format!("{words} (line {line}, column {column})"),
        None => words,
    }
}

/// The message and its `(line, column)`, when it ends in serde_json's ` at line L column C`.
fn split_place(message: &str) -> (&str, Option<(&str, &str)>) {
    let Some((what, place)) = message.rsplit_once(" at line ") else {
        return (message, None);
    };
    match place.split_once(" column ") {
        Some((line, column))
            if !line.is_empty()
                && !column.is_empty()
                && line.bytes().all(|b| b.is_ascii_digit())
                && column.bytes().all(|b| b.is_ascii_digit()) =>
        {
            (what, Some((line, column)))
        }
        _ => (message, None),
    }
}

/// serde's data errors: a value of the wrong type or range, a key missing, unknown or twice.
fn data_words(what: &str) -> Option<String> {
    if let Some(rest) = what
        .strip_prefix("invalid type: ")
        .or_else(|| what.strip_prefix("invalid value: "))
    {
        let (got, expected) = rest.split_once(", expected ")?;
        return Some(format!(
            "must be {}, not {}",
            expected_words(expected),
            got_words(got)
        ));
    }
    if let Some(rest) = what.strip_prefix("invalid length ") {
        let (len, expected) = rest.split_once(", expected ")?;
        return Some(if expected.starts_with("struct ") {
            "must be an object of keys ({\"key\": value, …}), not a list".to_string()
        } else {
            format!("must be {}, not a list of {len}", expected_words(expected))
        });
    }
    if let Some(key) = what.strip_prefix("missing field ") {
        return Some(format!("the key {key} is missing"));
    }
    if let Some(key) = what.strip_prefix("duplicate field ") {
        return Some(format!("the key {key} is given twice"));
    }
    if let Some(rest) = what.strip_prefix("unknown field ") {
        return Some(match rest.split_once(", expected ") {
            Some((key, allowed)) => format!(
                "unknown key {key}; the keys allowed here are {}",
                allowed.trim_start_matches("one of ")
            ),
            None => format!(
                "unknown key {}; no keys are allowed here",
                rest.split(", ").next().unwrap_or(rest)
            ),
        });
    }
    if let Some(rest) = what.strip_prefix("unknown variant ") {
        let (value, allowed) = rest.split_once(", expected ")?;
        return Some(format!(
            "{value} is not allowed; the allowed values are {}",
            allowed.trim_start_matches("one of ")
        ));
    }
    None
}

/// serde_json's syntax errors: the text is not JSON.
fn syntax_words(what: &str) -> Option<String> {
    let words = match what {
        "trailing comma" => "a comma before a closing bracket",
        "expected value" => "a value (number, text in double quotes, list, object, true, false or null) is expected here",
        "expected `,` or `}`" => "a comma or } is expected here",
        "expected `,` or `]`" => "a comma or ] is expected here",
        "expected `:`" => "a colon after the key is expected here",
        "key must be a string" => "keys must be in double quotes",
        "trailing characters" => "there is more text after the end of the JSON value",
        "invalid number" => "a number is malformed here",
        "number out of range" => "a number is too large",
        "control character (\\u0000-\\u001F) found while parsing a string" => {
            "a line break or control character inside text in double quotes"
        }
        w if w.starts_with("EOF while parsing") => "the text ends before the JSON value does (a bracket or quote is not closed, or the file is empty)",
        w if w.starts_with("expected ident") => "a word other than true, false or null (text must be in double quotes)",
        _ => return None,
    };
    Some(format!("not valid JSON: {words}"))
}

/// serde's "expected …" in words.
fn expected_words(expected: &str) -> String {
    match expected {
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number ≥ 0".into(),
        "isize" | "i64" | "i32" | "i16" | "i8" => "a whole number".into(),
        "f64" | "f32" => "a number".into(),
        "a string" => "text in double quotes".into(),
        "a boolean" => "true or false".into(),
        "a sequence" => "a list ([…])".into(),
        "a map" => "an object of keys ({\"key\": value, …})".into(),
        e if e.starts_with("struct ") => "an object of keys ({\"key\": value, …})".into(),
        e => e.to_string(),
    }
}

/// serde's "unexpected" value (`string "abc"`, ``integer `3` ``, …) in words.
fn got_words(got: &str) -> String {
    let quoted = |rest: &str| rest.trim_matches('`').to_string();
    if let Some(s) = got.strip_prefix("string ") {
        return format!("the text {s}");
    }
    for prefix in ["integer ", "floating point ", "boolean ", "character "] {
        if let Some(rest) = got.strip_prefix(prefix) {
            return quoted(rest);
        }
    }
    match got {
        "null" | "unit value" | "unit" => "null".into(),
        "sequence" => "a list".into(),
        "map" => "an object".into(),
        g => g.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::plain;
    use serde::Deserialize;

    /// The message serde_json gives for `text` read as `T`: the oracle is serde itself, so
    /// a change of its wording shows up here.
    fn serde_says<T: for<'de> Deserialize<'de>>(text: &str) -> String {
        serde_json::from_str::<T>(text)
            .err()
            .expect("an error")
            .to_string()
    }

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Config {
        gyros: usize,
        rate: f64,
        name: Option<String>,
        kind: Option<Kind>,
    }

    #[derive(Deserialize, Debug)]
    #[serde(rename_all = "snake_case")]
    enum Kind {
        Constant,
        Sine,
    }

    #[test]
    fn data_errors_name_what_is_allowed_and_what_was_given() {
        let cases: &[(&str, &str)] = &[
            (
                r#"{"gyros": "abc", "rate": 1}"#,
                r#"must be a whole number ≥ 0, not the text "abc" (line 1, column 15)"#,
            ),
            (
                r#"{"gyros": -1, "rate": 1}"#,
                "must be a whole number ≥ 0, not -1 (line 1, column 12)",
            ),
            (
                r#"{"gyros": 1.5, "rate": 1}"#,
                "must be a whole number ≥ 0, not 1.5 (line 1, column 13)",
            ),
            (
                r#"{"gyros": 2, "rate": true}"#,
                "must be a number, not true (line 1, column 25)",
            ),
            (
                r#"{"gyros": 2, "rate": 1, "name": 3}"#,
                "must be text in double quotes, not 3 (line 1, column 33)",
            ),
            (
                r#"{"gyros": 2}"#,
                "the key `rate` is missing (line 1, column 12)",
            ),
            (
                r#"{"gyros": 2, "gyros": 3, "rate": 1}"#,
                "the key `gyros` is given twice (line 1, column 20)",
            ),
            (
                r#"{"gyros": 2, "rate": 1, "gyro": 3}"#,
                "unknown key `gyro`; the keys allowed here are `gyros`, `rate`, `name`, `kind` (line 1, column 30)",
            ),
            (
                r#"{"gyros": 2, "rate": 1, "kind": "ramp"}"#,
                "`ramp` is not allowed; the allowed values are `constant` or `sine` (line 1, column 38)",
            ),
            (
                "[2, 1]",
                "must be an object of keys ({\"key\": value, …}), not a list (line 1, column 6)",
            ),
        ];
        for (text, want) in cases {
            let said = serde_says::<Config>(text);
            assert_eq!(plain(&said), *want, "serde said {said:?}");
        }
    }

    #[test]
    fn syntax_errors_say_the_text_is_not_json() {
        for (text, want) in [
            (r#"{"gyros": 2,}"#, "a comma before a closing bracket"),
            (r#"{"gyros": 2"#, "the text ends before the JSON value does"),
            ("", "the text ends before the JSON value does"),
            (r#"{gyros: 2}"#, "keys must be in double quotes"),
            (r#"{"gyros" 2}"#, "a colon after the key is expected here"),
            (r#"{"gyros": 2} x"#, "more text after the end"),
        ] {
            let said = serde_says::<serde_json::Value>(text);
            let p = plain(&said);
            assert!(p.starts_with("not valid JSON: "), "{said:?} → {p:?}");
            assert!(p.contains(want), "{said:?} → {p:?}");
            assert!(p.contains("(line "), "{said:?} → {p:?}");
        }
    }

    #[test]
    fn other_messages_are_kept() {
        let own = "expected a number or a list of numbers, one per gyro at line 1 column 96";
        assert_eq!(
            plain(own),
            "expected a number or a list of numbers, one per gyro (line 1, column 96)"
        );
        assert_eq!(plain("no place here"), "no place here");
        assert_eq!(plain("ends at line x column 3"), "ends at line x column 3");
    }
}
