//! The default outputs, byte for byte: `khepera compare --json` and `--csv` (30 seeds of every
//! learner and reference in a4) and `khepera train --learner L --json` for every learner, as
//! the fixtures in tests/golden saved them. Same seeds, same bytes.

mod common;

use std::path::{Path, PathBuf};

use common::succeeds;

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The first line where `got` and `want` differ, for the failure message.
fn first_difference(got: &[u8], want: &[u8]) -> String {
    let (got, want) = (String::from_utf8_lossy(got), String::from_utf8_lossy(want));
    match got
        .lines()
        .zip(want.lines())
        .enumerate()
        .find(|(_, (g, w))| g != w)
    {
        Some((i, (g, w))) => format!("line {}: got\n{g}\nwant\n{w}", i + 1),
        None => format!(
            "{} lines, want {}",
            got.lines().count(),
            want.lines().count()
        ),
    }
}

fn assert_same(what: &str, got: &[u8], fixture: &str) {
    let want = read(&golden(fixture));
    assert!(
        got == want.as_slice(),
        "{what} differs from tests/golden/{fixture}: {}",
        first_difference(got, &want)
    );
}

#[test]
fn compare_json_and_csv_are_the_fixtures() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let csv = dir.path().join("compare.csv");
    let out = succeeds(&[
        "compare",
        "--json",
        "--csv",
        csv.to_str().expect("UTF-8 path"),
    ]);
    assert_same("compare --json", &out.stdout, "compare.json");
    assert_same("compare --csv", &read(&csv), "compare.csv");
}

fn train_is_the_fixture(learner: &str) {
    let out = succeeds(&["train", "--learner", learner, "--json"]);
    assert_same(
        &format!("train --learner {learner} --json"),
        &out.stdout,
        &format!("train-{learner}.json"),
    );
}

#[test]
fn train_qtable_json_is_the_fixture() {
    train_is_the_fixture("qtable");
}

#[test]
fn train_hamming1_json_is_the_fixture() {
    train_is_the_fixture("hamming1");
}

#[test]
fn train_hamming2_json_is_the_fixture() {
    train_is_the_fixture("hamming2");
}

#[test]
fn train_cluster_json_is_the_fixture() {
    train_is_the_fixture("cluster");
}

#[test]
fn train_dyna_json_is_the_fixture() {
    train_is_the_fixture("dyna");
}

#[test]
fn train_qcon_json_is_the_fixture() {
    train_is_the_fixture("qcon");
}

#[test]
fn train_mlp_json_is_the_fixture() {
    train_is_the_fixture("mlp");
}

#[test]
fn train_som_json_is_the_fixture() {
    train_is_the_fixture("som");
}

#[test]
fn train_som_qvec_json_is_the_fixture() {
    train_is_the_fixture("som-qvec");
}
