//! A table of bad configs, each with the field its error must name and a phrase its message
//! must contain. A config that validates, or fails for another reason, fails the check.

use gyroarray::model::config::ArrayConfig;

const GOOD: &str = r#""sample_rate_hz": 10, "duration_s": 60, "gyros": 8, "arw_deg_rt_h": 0.0833, "rrw_deg_h_rt_h": 600"#;

/// (extra or replacing JSON members, field named, phrase in the message).
pub const CASES: &[(&str, &str, &str)] = &[
    (
        r#""rrw_correlation": -0.143"#,
        "rrw_correlation",
        "-0.142857 < ρ < 1",
    ),
    (r#""rrw_correlation": 1"#, "rrw_correlation", "< ρ < 1"),
    (
        r#""arw_correlation": -0.5"#,
        "arw_correlation",
        "−1/(N−1) for N = 8",
    ),
    (r#""gyros": 0"#, "gyros", "1 to 64 gyros"),
    (r#""gyros": 65"#, "gyros", "1 to 64 gyros"),
    (r#""gyros": -1"#, "gyros", "must be a whole number ≥ 0, not -1"),
    (r#""sample_rate_hz": 0"#, "sample_rate_hz", "greater than 0"),
    (
        r#""sample_rate_hz": 2e6"#,
        "sample_rate_hz",
        "between 1e-6 and 1000000 Hz",
    ),
    (
        r#""sample_rate_hz": 1e-300, "duration_s": 2e300"#,
        "sample_rate_hz",
        "between 1e-6",
    ),
    (
        r#""arw_deg_rt_h": 1e308"#,
        "arw_deg_rt_h",
        "outside any gyro's range",
    ),
    (
        r#""quantization_deg_s": 5e-324"#,
        "quantization_deg_s",
        "at least 1e-12",
    ),
    (
        r#""input": {"kind": "sine", "amplitude_deg_s": 1e308, "frequency_hz": 1}"#,
        "input.amplitude_deg_s",
        "outside any gyro's range",
    ),
    (r#""duration_s": -5"#, "duration_s", "greater than 0"),
    (
        r#""duration_s": 1.05"#,
        "duration_s",
        "not a whole number of samples",
    ),
    (r#""duration_s": 0.1"#, "duration_s", "at least 2 samples"),
    (r#""duration_s": 1e9"#, "duration_s", "above the limit"),
    (
        r#""arw_deg_rt_h": -1"#,
        "arw_deg_rt_h",
        "0 (absent) or positive",
    ),
    (
        r#""arw_deg_rt_h": [1, 2, 3]"#,
        "arw_deg_rt_h",
        "has 3 entries but the array has 8 gyros",
    ),
    (
        r#""rrw_deg_h_rt_h": [1, 1, 1, 1, 1, 1, 1, -2]"#,
        "rrw_deg_h_rt_h[8]",
        "0 (absent) or positive",
    ),
    (
        r#""arw_deg_rt_h": "0.1""#,
        "arw_deg_rt_h",
        "a number or a list of numbers",
    ),
    (
        r#""rrw_correlation": [[1, 0.2], [0.2, 1]]"#,
        "rrw_correlation",
        "has 2 entries",
    ),
    (
        r#""gyros": 2, "rrw_correlation": [[1, 0.2], [0.3, 1]]"#,
        "rrw_correlation",
        "not symmetric",
    ),
    (
        r#""gyros": 2, "rrw_correlation": [[1, 0.2], [0.2, 0.9]]"#,
        "rrw_correlation",
        "entry (2, 2) is 0.9",
    ),
    (
        r#""gyros": 2, "rrw_correlation": [[1, 1.5], [1.5, 1]]"#,
        "rrw_correlation[2][1]",
        "[−1, 1]",
    ),
    (
        r#""gyros": 3, "rrw_correlation": [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]]"#,
        "rrw_correlation",
        "not positive definite",
    ),
    (
        r#""gyros": 2, "rrw_correlation": [[1, 0.2], [0.2]]"#,
        "rrw_correlation[2]",
        "has 1 entries",
    ),
    (
        r#""bias_instability_deg_h": 5, "bias_corr_time_s": 100"#,
        "bias_corr_time_s",
        "gauss_markov_sigma_deg_h (stationary σ, °/h) and gauss_markov_time_s (correlation time, s), and bias_instability_deg_h is IEEE 952's flicker coefficient B",
    ),
    (
        r#""gauss_markov_sigma_deg_h": 5"#,
        "gauss_markov_time_s",
        "0 is not allowed; a Gauss–Markov bias (gauss_markov_sigma_deg_h > 0) needs a correlation time above 0 s",
    ),
    (
        r#""gyros": 2, "gauss_markov_sigma_deg_h": [0, 5], "gauss_markov_time_s": [10, -1]"#,
        "gauss_markov_time_s[2]",
        "0 (absent) or positive",
    ),
    (
        r#""gauss_markov_sigma_deg_h": -3, "gauss_markov_time_s": 10"#,
        "gauss_markov_sigma_deg_h",
        "0 (absent) or positive",
    ),
    (
        r#""bias_instability_deg_h": [1, 2]"#,
        "bias_instability_deg_h",
        "has 2 entries but the array has 8 gyros",
    ),
    (
        r#""rate_ramp_deg_h2": 2e9"#,
        "rate_ramp_deg_h2",
        "magnitudes above 1e9 in this key's unit are outside any gyro's range",
    ),
    (
        r#""rate_ramp_deg_h2": "steep""#,
        "rate_ramp_deg_h2",
        "a number or a list of numbers",
    ),
    (
        r#""angle_quantization_deg": -1e-3"#,
        "angle_quantization_deg",
        "0 (absent) or positive",
    ),
    (
        r#""gyros": 2, "angle_quantization_deg": [1e-3, 1e-15]"#,
        "angle_quantization_deg[2]",
        "an angle quantization Q is 0 (none) or at least 1e-12 °",
    ),
    (r#""range_deg_s": 0"#, "range_deg_s", "positive"),
    (
        r#""quantization_deg_s": -0.1"#,
        "quantization_deg_s",
        "0 (absent) or positive",
    ),
    (
        r#""input": {"kind": "sine", "amplitude_deg_s": 1, "frequency_hz": 6}"#,
        "input.frequency_hz",
        "Nyquist frequency 5 Hz",
    ),
    (
        r#""input": {"kind": "sine", "amplitude_deg_s": 1}"#,
        "input",
        "frequency_hz is required",
    ),
    (
        r#""input": {"kind": "constant", "rate_deg_s": 1, "at_s": 2}"#,
        "input",
        "at_s does not belong",
    ),
    (
        r#""input": {"kind": "ramp"}"#,
        "input",
        "kind \"ramp\" is not known",
    ),
    (
        r#""input": {"kind": "sine", "amplitude_deg_s": "big", "frequency_hz": 1}"#,
        "input.amplitude_deg_s",
        "must be a number, not the text \"big\"",
    ),
    (
        r#""filter": {"sqrt_q_omega_deg_h_rt_s": 0}"#,
        "filter.sqrt_q_omega_deg_h_rt_s",
        "greater than 0",
    ),
    (
        r#""filter": {"sqrt_q": 1}"#,
        "filter.sqrt_q",
        "unknown key `sqrt_q`; the keys allowed here are",
    ),
    (r#""gyro": 8"#, "gyro", "unknown key `gyro`"),
    (r#""gyros": 8,"#, "", "not valid JSON: a comma before a closing bracket"),
];

/// Builds the config text for a case: the good members, with the case's keys replaced.
pub fn case_json(members: &str) -> String {
    let mut fields: Vec<String> = GOOD.split(", ").map(String::from).collect();
    let overriding: Vec<&str> = members.split(", \"").collect();
    for m in &overriding {
        let key = m.trim_start_matches('"').split('"').next().unwrap_or("");
        fields.retain(|f| !f.starts_with(&format!("\"{key}\"")));
    }
    format!("{{{}, {members}}}", fields.join(", "))
}

/// Every case fails with its field and phrase.
pub fn check_all() -> Result<(), String> {
    for &(members, field, phrase) in CASES {
        let json = case_json(members);
        let err = match ArrayConfig::from_json(&json).and_then(|c| c.validate()) {
            Ok(_) => return Err(format!("{json}: accepted, expected an error about {field}")),
            Err(e) => e,
        };
        let msg = err.to_string();
        if err.field() != field || !msg.contains(phrase) {
            return Err(format!("{json}: got field '{}' and message '{msg}'; expected field '{field}' and '{phrase}'", err.field()));
        }
    }
    Ok(())
}
