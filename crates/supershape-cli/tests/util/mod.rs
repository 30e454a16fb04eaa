//! The harness the CLI's integration tests share: run the binary, read its JSON, check a
//! failure is one line, scratch paths.

#![allow(dead_code)] // each test file uses its own share of these

use std::path::PathBuf;
use std::process::{Command, Output};

pub fn supershape(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_supershape")).args(args).output().expect("binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn json(args: &[&str]) -> serde_json::Value {
    let o = supershape(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// Bad input: a non-zero exit and one line of error.
pub fn fails_in_one_line(args: &[&str]) {
    let o = supershape(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.lines().count() == 1, "{args:?}: {err}");
}

/// A path in Cargo's per-target scratch directory (`target/tmp`), so runs do not pile up in `/tmp`.
pub fn temp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A file of `tests/data/other-tools` (made by trimesh and matplotlib).
pub fn other_tools(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/other-tools").join(name).display().to_string()
}
