//! Guards what a failing command leaves of the files that were there, and that every output
//! and port is checked before the work: a busy `--live` port or any later check failing leaves
//! an existing `--mcap`, `--save`, `--trace`, `--csv` or figure byte for byte as it was; the
//! names are checked (a directory's spelling, lengths, derived names) and the port bound before
//! any learning; a legal 250-byte name works; a non-loopback `--live` address is warned about;
//! names read from files are printed with their control characters escaped.

use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod common;

use common::{assert_success, fails, khepera, succeeds, words, words_then};

fn s(path: &Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

/// A port that is in use for as long as the listener lives.
fn busy_port() -> (TcpListener, String) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = format!("127.0.0.1:{}", listener.local_addr().unwrap().port());
    (listener, addr)
}

/// Files given as outputs, with bytes that are no valid output: each must stay as it is.
struct OldFiles {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl OldFiles {
    fn new(dir: &Path, names: &[&str]) -> Self {
        let files = names
            .iter()
            .map(|name| {
                let path = dir.join(name);
                let bytes = format!("the old {name}, to be kept").into_bytes();
                std::fs::write(&path, &bytes).unwrap();
                (path, bytes)
            })
            .collect();
        Self { files }
    }

    fn path(&self, k: usize) -> &str {
        s(&self.files[k].0)
    }

    /// Every file has its old bytes, and no other file appeared beside them.
    fn unchanged(&self, what: &str) {
        for (path, bytes) in &self.files {
            let now = std::fs::read(path).unwrap_or_default();
            assert_eq!(&now, bytes, "{what}: {} changed", path.display());
        }
        let dir = self.files[0].0.parent().unwrap();
        let names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| !e.file_type().unwrap().is_dir())
            .map(|e| e.file_name().into_string().unwrap())
            .filter(|n| {
                !self
                    .files
                    .iter()
                    .any(|(p, _)| p.file_name().unwrap() == &n[..])
            })
            .collect();
        assert!(names.is_empty(), "{what}: left {names:?}");
    }
}

#[test]
fn a_busy_live_port_leaves_every_old_output_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let models = tempfile::tempdir().unwrap();
    let model = models.path().join("q.kmodel");
    common::train_qtable(&model, &["--iterations", "20"]);
    let old = OldFiles::new(dir.path(), &["old.mcap", "old.svg", "old.kmodel"]);
    let (_listener, addr) = busy_port();
    let mut commands: Vec<Vec<&str>> = vec![
        vec![
            "run",
            "--steps",
            "50",
            "--mcap",
            old.path(0),
            "--trace",
            old.path(1),
        ],
        words_then(
            "train --learner qtable --runs 1 --iterations 50 --mcap",
            &[old.path(0), "--save", old.path(2)],
        ),
        words_then(
            "control --robot sim --cycles 5 --controller model --model",
            &[
                s(&model),
                "--learn",
                "--save",
                old.path(2),
                "--mcap",
                old.path(0),
            ],
        ),
    ];
    for args in &mut commands {
        args.extend(["--live", &addr]);
        let err = fails(args);
        assert!(
            err.contains(&format!("cannot serve the live view on {addr}")),
            "{args:?}: {err}"
        );
        old.unchanged(args[0]);
    }
}

#[test]
fn a_later_check_failing_leaves_every_old_output_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let old = OldFiles::new(
        dir.path(),
        &["old.mcap", "old.svg", "old.kmodel", "old.csv"],
    );
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "run",
                "--mcap",
                old.path(0),
                "--trace",
                old.path(1),
                "--live",
                "nohost",
            ],
            "expected HOST:PORT",
        ),
        (
            vec!["run", "--mcap", old.path(0), "--arena", "no-such-arena"],
            "no-such-arena",
        ),
        (
            vec![
                "train",
                "--learner",
                "qtable",
                "--mcap",
                old.path(0),
                "--save",
                old.path(2),
                "--record-q",
            ],
            "--record-q records a map's",
        ),
        (
            words_then(
                "control --robot sim --cycles 5 --mcap",
                &[old.path(0), "--live", "127.0.0.1:99999"],
            ),
            "is not 0-65535",
        ),
        (
            vec!["compare", "--learners", "nosuch", "--csv", old.path(3)],
            "unknown learner `nosuch`",
        ),
    ];
    for (args, reason) in cases {
        let err = fails(&args);
        assert!(err.contains(reason), "{args:?}: {err}");
        old.unchanged(args[0]);
    }
    // The figures of `compare --out`, and its cell recordings.
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("mcap")).unwrap();
    let figures = OldFiles::new(&out, &["l_plus.svg", "l_minus.svg"]);
    let cells = OldFiles::new(&out.join("mcap"), &["qtable-seed1.mcap"]);
    for (extra, reason) in [
        (vec!["--test-arena", "no-such-arena"], "no-such-arena"),
        (vec!["--every", "0"], "every"),
    ] {
        let mut args = words_then(
            "compare --learners qtable --runs 1 --budget 50 --out",
            &[s(&out), "--mcap", "--csv", old.path(3)],
        );
        args.extend(extra);
        let err = fails(&args);
        assert!(err.contains(reason), "{args:?}: {err}");
        figures.unchanged("compare --out");
        cells.unchanged("compare --out --mcap");
        old.unchanged("compare --csv");
    }
}

#[test]
fn a_figure_name_that_is_a_directory_is_refused_before_the_comparison() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("l_plus.svg")).unwrap();
    let csv = dir.path().join("rows.csv");
    let err = fails(&words_then(
        "compare --learners qtable --runs 1 --budget 100 --csv",
        &[s(&csv), "--out", s(&out)],
    ));
    assert!(
        err.contains("l_plus.svg: is a directory, not a regular file"),
        "{err}"
    );
    // The comparison never ran: it would have written the CSV before the figures.
    assert!(!csv.exists(), "the comparison ran before the check");
}

#[test]
fn a_save_into_a_directory_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let models = dir.path().join("models");
    std::fs::create_dir(&models).unwrap();
    let slash = format!("{}/", s(&models));
    for runs in ["1", "2"] {
        let err = fails(&[
            "train",
            "--learner",
            "qtable",
            "--runs",
            runs,
            "--iterations",
            "20",
            "--save",
            &slash,
        ]);
        assert!(
            err.contains("ends with `/`, so it names a directory"),
            "{err}"
        );
    }
    let err = fails(&words(
        "train --learner qtable --runs 2 --iterations 20 --save .",
    ));
    assert!(err.contains("its last part `.` names a directory"), "{err}");
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "something was written beside the directory");
    assert_eq!(std::fs::read_dir(&models).unwrap().count(), 0);
}

#[test]
fn every_picture_command_refuses_a_directory_spelling_before_its_work() {
    let dir = tempfile::tempdir().unwrap();
    let slash = format!("{}/", s(dir.path()));
    let model = dir.path().join("som.kmodel");
    succeeds(&words_then(
        "train --learner som --runs 1 --iterations 5 --test-moves 5 --save",
        &[s(&model)],
    ));
    let recording = dir.path().join("rec.mcap");
    succeeds(&words_then(
        "run --runs 1 --steps 20 --mcap",
        &[s(&recording)],
    ));
    for args in [
        vec!["sensor-response", "--svg", &slash],
        vec!["inspect", s(&model), "--svg", &slash],
        vec!["trace", s(&recording), "--svg", &slash],
        vec!["run", "--steps", "20", "--trace", &slash],
        vec!["run", "--steps", "20", "--mcap", &slash],
        words_then("compare --learners qtable --runs 1 --csv", &[&slash]),
    ] {
        let err = fails(&args);
        assert!(
            err.contains("ends with `/`, so it names a directory"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("written to"), "{args:?}: {err}");
    }
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 2, "something was written");
}

#[test]
fn names_at_the_length_limit_work_and_derived_names_beyond_it_fail_first() {
    let dir = tempfile::tempdir().unwrap();
    let name = |ext: &str| {
        dir.path()
            .join(format!("{}{ext}", "n".repeat(250 - ext.len())))
    };
    // 250 bytes: the outputs are written (their temporaries fit the limit too).
    let trace = name(".svg");
    succeeds(&["run", "--runs", "1", "--steps", "30", "--trace", s(&trace)]);
    assert!(trace.is_file());
    let models = tempfile::tempdir().unwrap();
    let start = models.path().join("q.kmodel");
    common::train_qtable(&start, &["--iterations", "20"]);
    // `control --learn --save FILE` saves a failed run's model as `FILE.partial`: that name
    // must fit too, so 247 bytes is its longest name, and 250 bytes is refused before the
    // robot moves.
    let control = |model: &Path| {
        khepera(&words_then(
            "control --robot sim --cycles 10 --controller model --model",
            &[s(&start), "--learn", "--save", s(model)],
        ))
    };
    let model = dir.path().join(format!("{}.kmodel", "n".repeat(240)));
    assert_success(&control(&model));
    assert!(model.is_file(), "the learned model was not saved");
    let too_long = name(".kmodel");
    let out = control(&too_long);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains(".kmodel.partial until it is complete, and its file name is 258 bytes"),
        "{err}"
    );
    assert!(!too_long.exists());
    let csv = name(".csv");
    succeeds(&words_then(
        "compare --learners qtable --runs 1 --budget 50 --csv",
        &[s(&csv)],
    ));
    assert!(csv.is_file());
    // Derived names longer than the limit: refused before any learning or recording.
    let save = dir.path().join(format!("{}.kmodel", "m".repeat(245)));
    let mcap = dir.path().join("rec.mcap");
    let err = fails(&words_then(
        "train --learner qtable --runs 2 --save",
        &[s(&save), "--mcap", s(&mcap)],
    ));
    assert!(
        err.contains(
            "-run1.kmodel: cannot be written: its file name is 257 bytes, longer than \
                      the 255 bytes a file name may have"
        ),
        "{err}"
    );
    assert!(!mcap.exists(), "the run started before the check");
    let recording = name(".mcap");
    let err = fails(&["run", "--steps", "30", "--mcap", s(&recording)]);
    assert!(
        err.contains(".mcap.partial until it is complete, and its file name is 258 bytes"),
        "{err}"
    );
    let long = dir.path().join("n".repeat(256));
    let err = fails(&["run", "--steps", "30", "--trace", s(&long)]);
    assert!(
        err.contains("its file name is 256 bytes, longer than the 255"),
        "{err}"
    );
}

#[test]
fn train_with_a_busy_port_fails_before_any_run_starts() {
    let (_listener, addr) = busy_port();
    let started = Instant::now();
    // Four runs of ten million learning moves take minutes (two at a time on two cores: a run
    // started beside the first would go on to its end); the port is bound before the first.
    let err = fails(&words_then(
        "train --learner qtable --runs 4 --iterations 10000000 --test-moves 10 --live",
        &[&addr],
    ));
    assert!(err.contains("cannot serve the live view"), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(15),
        "failed only after {:?}",
        started.elapsed()
    );
}

#[test]
fn a_non_loopback_live_address_is_warned_about() {
    let warning = "serves beyond this machine, and the Foxglove WebSocket protocol has no \
                   authentication";
    let run = |addr: &str| {
        let out = succeeds(&["run", "--runs", "1", "--steps", "20", "--live", addr]);
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let err = run("0.0.0.0:0");
    assert!(
        err.contains(&format!("warning: --live 0.0.0.0:0 {warning}")),
        "{err}"
    );
    for local in ["127.0.0.1:0", "localhost:0", "[::1]:0"] {
        let err = run(local);
        if err.contains("cannot serve") {
            continue; // no IPv6 loopback here
        }
        assert!(!err.contains("warning"), "{local}: {err}");
    }
}

#[test]
fn names_from_files_are_printed_with_control_characters_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let arena = dir.path().join("evil.toml");
    let a4 = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../khepera-sim/arenas/a4.toml"
    ))
    .unwrap();
    std::fs::write(
        &arena,
        a4.replace("name = \"a4\"", "name = \"evil\\u001b[31m\""),
    )
    .unwrap();
    let out = khepera(&["run", "--runs", "1", "--steps", "20", "--arena", s(&arena)]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("evil\\u{1b}[31m"), "{stdout}");
    assert!(
        !stdout.contains('\x1b'),
        "a raw escape reached the terminal: {stdout:?}"
    );
    let json = succeeds(&words_then(
        "run --runs 1 --steps 20 --arena",
        &[s(&arena), "--json"],
    ));
    let report: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(
        report["arena"], "evil\x1b[31m",
        "JSON keeps the name, escaped by JSON"
    );
    assert!(!json.stdout.contains(&0x1b));
}
