//! Every `--json` document is valid against the schema `gyroarray schema COMMAND` prints
//! (the page's analysis is checked against it in `page_alike.rs`), and the schema refuses a
//! document that breaks the format.

use std::path::Path;

use serde_json::Value;

mod common;
use common::{assert_valid, gyroarray, json, schema_validator};

fn fixture(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/logs")
        .join(name);
    path.to_str().unwrap().to_string()
}

#[test]
fn each_commands_json_is_valid_against_its_schema() {
    let euroc = fixture("euroc_imu0.csv");
    let bag = fixture("rosbags_ros1_static.bag");
    let cases: [(&str, Vec<&str>); 11] = [
        ("analyse", vec![&euroc, "--rrw", "20"]),
        ("analyse", vec![&bag]),
        ("allan", vec![&euroc]),
        ("identify", vec![&euroc]),
        ("psd", vec![&euroc]),
        ("correlate", vec![&bag]),
        // A gapped record whose RRW the Allan method cannot estimate: the refusal is a document too.
        ("correlate", vec![&euroc]),
        ("correlate", vec![&bag, "--method", "paper"]),
        ("theory", vec!["--gyros", "4", "--rho", "-0.1"]),
        (
            "plan",
            vec![
                "--preset",
                "experiment",
                "--term",
                "rrw",
                "--precision",
                "0.2",
            ],
        ),
        ("gain", vec!["--preset", "experiment", "--trace", "3"]),
    ];
    for (command, args) in cases {
        let mut argv = vec![command];
        argv.extend(args.iter().copied());
        argv.push("--json");
        let doc = json(&gyroarray(&argv));
        assert_valid(&schema_validator(command), &doc, &argv.join(" "));
    }
    // The documents whose schema takes more than the command's name.
    let others: [(&[&str], Vec<&str>); 8] = [
        (&["reproduce", "table1"], vec!["reproduce", "table1"]),
        (&["reproduce", "table5"], vec!["reproduce", "table5"]),
        (&["reproduce", "tables2-4"], vec!["reproduce", "tables2-4"]),
        (&["reproduce", "fig4"], vec!["reproduce", "fig4"]),
        (&["reproduce", "fig2"], vec!["reproduce", "fig2"]),
        (&["reproduce", "fig11"], vec!["reproduce", "fig11"]),
        (&["export"], vec!["export", &euroc, "--to", "passport"]),
        (&["export-tool"], vec!["export", &euroc, "--to", "kalibr"]),
    ];
    for (schema, mut argv) in others {
        argv.push("--json");
        let doc = json(&gyroarray(&argv));
        let mut schema_argv = vec!["schema"];
        schema_argv.extend(schema);
        let validator = jsonschema::validator_for(&json(&gyroarray(&schema_argv))).unwrap();
        assert_valid(&validator, &doc, &argv.join(" "));
    }
    let bare = gyroarray(&["schema", "reproduce"]);
    assert!(!bare.status.success());
    let err = String::from_utf8_lossy(&bare.stderr);
    assert!(err.contains("name the result: one of table1"), "{err}");
}

/// A wrong type, a missing key and a value outside an enum are each refused, so a document
/// that drifts from the types fails the checks above.
#[test]
fn the_schema_refuses_a_document_that_breaks_the_format() {
    let schema = schema_validator("analyse");
    let good = json(&gyroarray(&[
        "analyse",
        &fixture("euroc_imu0.csv"),
        "--json",
    ]));
    assert!(schema.is_valid(&good));
    let broken: [fn(&mut Value); 3] = [
        |d| d["record"]["gyros"] = "three".into(),
        |d| {
            d.as_object_mut().unwrap().remove("channels");
        },
        |d| {
            let channel = d["channels"]
                .as_object_mut()
                .unwrap()
                .values_mut()
                .next()
                .unwrap();
            channel["summary"]["best"]["arw_deg_rt_h"]["method"] = "guessed".into();
        },
    ];
    for (i, breaks) in broken.iter().enumerate() {
        let mut doc = good.clone();
        breaks(&mut doc);
        assert!(!schema.is_valid(&doc), "broken document {i} passed");
    }
}
