//! Error messages quote at most a short prefix of the offending input (issue 14): a 200 kB
//! CSV cell, a 200 kB class name in a dataset JSON or a 200 kB token of an iCub file gives a
//! one-line message of a few hundred bytes, from the library and on the binary's stderr.

use std::path::Path;
use std::process::Command;

use tactile_core::quote::MAX_QUOTED_CHARS;
use tactile_eval::io::{self, CsvOptions};

/// A message that quotes input is at most this long (path of a temp dir included).
const MAX_LEN: usize = 400;

fn assert_short(msg: &str, needle: &str) {
    assert!(
        msg.len() < MAX_LEN,
        "{} bytes: {}",
        msg.len(),
        &msg[..MAX_LEN]
    );
    assert_eq!(msg.lines().count(), 1, "{msg}");
    assert!(msg.contains(needle), "`{needle}` missing from {msg}");
    assert!(msg.contains('…'), "no ellipsis in {msg}");
}

/// A 2-row CSV whose `f2` cell of row 2 is 200 000 digits: a number too large for an f64,
/// so the reader refuses it as infinite.
fn huge_cell_csv(dir: &Path) -> std::path::PathBuf {
    let huge = "9".repeat(200_000);
    let text = format!("f1,f2,label\n1,2,a\n3,{huge},b\n4,5,a\n6,7,b\n");
    let p = dir.join("huge.csv");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_200_kb_numeric_csv_cell_gives_a_short_message() {
    let dir = tempfile::tempdir().unwrap();
    let p = huge_cell_csv(dir.path());
    let e = io::read_csv_table(&p, &CsvOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert_short(&msg, "expected a finite number");
    assert!(msg.contains(&format!("{}… (200000 bytes)", "9".repeat(MAX_QUOTED_CHARS))));
    assert!(msg.contains(":3:"), "line 3 named: {msg}");
}

#[test]
fn a_200_kb_csv_cell_stays_one_short_line_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let p = huge_cell_csv(dir.path());
    let o = Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args([
            "eval",
            "--data",
            p.to_str().unwrap(),
            "--label-col",
            "label",
        ])
        .args(["--classifiers", "gaussian_nb"])
        .args(["--out", dir.path().join("out").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_short(err.trim_end(), "expected a finite number");
}

#[test]
fn a_200_kb_string_in_a_dataset_json_gives_a_short_message() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("d.json");
    // a string where a number belongs: serde_json quotes it whole in its own message
    let huge = "x".repeat(200_000);
    let text = format!(
        "{{\"format\":\"tactile-dataset\",\"version\":1,\"kind\":\"tabular\",\"data\":{{\"x\":\"{huge}\"}}}}"
    );
    std::fs::write(&p, text).unwrap();
    let msg = io::read_dataset(&p).unwrap_err().to_string();
    assert_short(&msg, "d.json");
}

#[test]
fn a_200_kb_token_in_an_icub_file_gives_a_short_message() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("grasp.txt");
    let huge = "7e".repeat(100_000);
    // the header, then a slice's encoder line whose first token is not a number
    std::fs::write(&p, format!("-10000\n{huge} 0 0 0 0 0 0 0 0\n")).unwrap();
    let e = io::read_icub_file(&p, false).unwrap_err();
    let msg = e.to_string();
    assert_short(&msg, "is not a finite number");
}
