//! `gyroarray analyse --json` and the page's analysis of the same file with the same options
//! (`analyseData` of `gyroarray-web`: `log_analysis::analyse_source`) are the same document.

use std::path::Path;

use gyroarray::model::config::DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S;
use serde_json::{json, Value};

mod common;
use common::{assert_valid, gyroarray, json, schema_validator};

/// The CLI's document and the page's for `file` (a fixture under `tests/fixtures/logs`), the
/// CLI given `args` and the page the same options as its JSON `options`.
fn both(file: &str, args: &[&str], options: &Value) -> (Value, Value) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/logs")
        .join(file);
    let mut cli_args = vec!["analyse", path.to_str().unwrap(), "--json"];
    cli_args.extend(args);
    let cli = json(&gyroarray(&cli_args));
    let bytes = std::fs::read(&path).unwrap();
    let page =
        gyroarray_web::log_analysis::analyse_source(&mut &bytes[..], &options.to_string(), || ())
            .unwrap_or_else(|_| panic!("the page analyses {file}"));
    (cli, serde_json::from_str(&page).unwrap())
}

/// The page's document holds the CLI's and more: `view.analysis` is the same `RunAnalysis`
/// (the rest of `view` is the page's charts and tables made from it), and `read.gaps` the
/// gaps the CLI puts beside it (`WithGaps`; the rest of `read` the CLI prints on stderr).
/// Both documents are valid against `gyroarray schema analyse`.
#[test]
fn analyse_json_is_the_pages_analysis_of_the_same_file() {
    let cases = [
        // Gaps, a typed RRW so the filter runs, √q_ω and a fit range that are not the defaults.
        (
            "euroc_imu0.csv",
            &["--rrw", "20", "--sqrt-q-omega", "5000", "--tau-min", "0.02"][..],
            json!({"typed_rrw": 20.0, "sqrt_q_omega": 5000.0, "tau_min": 0.02}),
        ),
        // A ROS bag without gaps, the CLI's defaults.
        (
            "rosbags_ros1_static.bag",
            &[],
            json!({"typed_rrw": null, "sqrt_q_omega": DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S}),
        ),
    ];
    for (file, args, opts) in cases {
        let mut options = json!({"name": file, "rate_hz": null, "drop_rows": false,
            "columns": "", "units": "", "topics": ""});
        options
            .as_object_mut()
            .unwrap()
            .extend(opts.as_object().unwrap().clone());
        let (mut cli, page) = both(file, args, &options);
        let schema = schema_validator("analyse");
        assert_valid(&schema, &cli, &format!("the CLI's {file}"));
        let mut pages = page["view"]["analysis"].clone();
        if !page["read"]["gaps"].as_array().unwrap().is_empty() {
            pages["gaps"] = page["read"]["gaps"].clone();
        }
        assert_valid(&schema, &pages, &format!("the page's {file}"));
        let gaps = cli.as_object_mut().unwrap().remove("gaps");
        assert_eq!(cli, page["view"]["analysis"], "{file}");
        let page_gaps = page["read"]["gaps"].as_array().unwrap();
        match gaps {
            Some(gaps) => assert_eq!(&gaps, &page["read"]["gaps"], "{file}"),
            None => assert!(page_gaps.is_empty(), "{file}: {page_gaps:?}"),
        }
        assert_eq!(cli["channels"].as_object().unwrap().len(), 3, "{file}");
        // Only the typed RRW completes a model: the filter's part is compared too.
        assert_eq!(cli["model"].is_null(), args.is_empty(), "{file}");
    }
}
