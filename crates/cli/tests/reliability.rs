//! Guards what the commands do with hostile files and failing outputs: stdout on a full device
//! is an error; a file on a full file system is an error, never "written", and leaves an earlier
//! recording as it was; outputs are checked
//! before the work (missing directory, a directory, a device, a read-only place) and never
//! overwrite an input or another output; `--save` follows links, keeps the mode and removes a
//! dead writer's temporary; inputs that are not regular files (`/dev/zero`, a FIFO with no
//! writer) or are over their limit are refused without being read; and each error says what is
//! wrong.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{KHEPERA, fails, words, words_then};

/// Runs `args`, which must succeed; returns stderr (what it wrote where).
fn ok(args: &[&str]) -> String {
    String::from_utf8_lossy(&common::succeeds(args).stderr).into_owned()
}

fn s(path: &Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

/// A short training of one map.
const TRAIN: &str = "train --learner som --runs 1 --iterations 5 --test-moves 5";

/// A comparison of one learner on one seed, 20 moves at most.
const COMPARE_SOM: &str = "compare --learners som --runs 1 --budget 20";

fn train_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    words(TRAIN)
        .into_iter()
        .chain(extra.iter().copied())
        .collect()
}

fn model(dir: &Path) -> PathBuf {
    let path = dir.join("som.kmodel");
    ok(&train_args(&["--save", s(&path)]));
    path
}

fn recording(dir: &Path) -> PathBuf {
    let path = dir.join("rec.mcap");
    ok(&["run", "--runs", "1", "--steps", "100", "--mcap", s(&path)]);
    path
}

/// A small file system mounted at a temporary directory, unmounted on drop; `None` (with the
/// reason printed) where mounting is not allowed.
struct Tmpfs {
    dir: tempfile::TempDir,
}

impl Tmpfs {
    fn mount(options: &str) -> Option<Self> {
        let dir = tempfile::tempdir().unwrap();
        let status = Command::new("mount")
            .args(["-t", "tmpfs", "-o", options, "tmpfs", s(dir.path())])
            .stderr(Stdio::null())
            .status();
        match status {
            Ok(st) if st.success() => Some(Self { dir }),
            _ => {
                eprintln!(
                    "SKIPPED: cannot mount a tmpfs ({options}) here (needs root): the full and \
                     read-only file system cases are not exercised"
                );
                None
            }
        }
    }

    /// Fills the file system: nothing more can be written to a file.
    fn fill(&self) {
        use std::io::Write;
        let mut f = std::fs::File::create(self.dir.path().join("filler")).unwrap();
        let block = [0u8; 4096];
        while f.write_all(&block).is_ok() {}
        let _ = f.sync_all();
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.dir.path()).status();
    }
}

#[test]
fn every_command_fails_when_stdout_cannot_be_written() {
    let dir = tempfile::tempdir().unwrap();
    let model = model(dir.path());
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let commands: Vec<Vec<&str>> = vec![
        vec!["run", "--runs", "1", "--steps", "20", "--json"],
        vec!["run", "--runs", "1", "--steps", "20"],
        vec!["arenas"],
        vec!["sensor-response"],
        vec!["inspect", s(&model)],
        vec!["inspect", s(&model), "--json"],
        train_args(&[]),
        [&words(COMPARE_SOM)[..], &["--json"]].concat(),
    ];
    for args in commands {
        let out = Command::new(KHEPERA)
            .args(&args)
            .stdout(full())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded on /dev/full");
        assert!(
            stderr.contains("cannot write the results to stdout")
                && stderr.contains("No space left on device"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_full_file_system_is_an_error_not_written() {
    let Some(fs) = Tmpfs::mount("size=64k") else {
        return;
    };
    fs.fill();
    let svg = fs.path().join("figure2.svg");
    let err = fails(&["sensor-response", "--svg", s(&svg)]);
    assert!(err.contains("No space left on device"), "{err}");
    assert!(!err.contains("written"), "{err}");
    let save = fs.path().join("m.kmodel");
    let err = fails(&train_args(&["--save", s(&save)]));
    assert!(err.contains("No space left on device"), "{err}");
    assert!(!err.contains("saved"), "{err}");
    assert!(!save.exists(), "a partial model was left");
    let csv = fs.path().join("rows.csv");
    let err = fails(&[&words(COMPARE_SOM)[..], &["--csv", s(&csv)][..]].concat());
    assert!(err.contains("No space left on device"), "{err}");
    let names: Vec<_> = std::fs::read_dir(fs.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["filler"], "temporaries left behind");
}

#[test]
fn a_write_failing_at_the_end_leaves_the_old_recording_and_model_as_they_were() {
    let Some(fs) = Tmpfs::mount("size=64k") else {
        return;
    };
    fs.fill();
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("old.mcap");
    std::fs::write(&mcap, b"an earlier recording").unwrap();
    let svg = fs.path().join("trace.svg");
    let err = fails(&words_then(
        "run --runs 1 --steps 300 --mcap",
        &[s(&mcap), "--trace", s(&svg)],
    ));
    assert!(err.contains("No space left on device"), "{err}");
    assert_eq!(std::fs::read(&mcap).unwrap(), b"an earlier recording");
    // What the run recorded stays beside it, complete, under the partial name.
    let partial = dir.path().join("old.mcap.partial");
    let rec = khepera_record::Recording::open(&partial).unwrap();
    assert!(rec.complete && rec.steps() == 300, "{}", rec.steps());
    std::fs::remove_file(&partial).unwrap();
    // Training: the model cannot be saved, the recording of the run stays partial.
    let save = fs.path().join("m.kmodel");
    let err = fails(&train_args(&["--mcap", s(&mcap), "--save", s(&save)]));
    assert!(err.contains("No space left on device"), "{err}");
    assert_eq!(std::fs::read(&mcap).unwrap(), b"an earlier recording");
    assert!(partial.is_file());
}

#[test]
fn the_same_file_as_input_and_output_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("X");
    let err = fails(&train_args(&["--save", s(&x), "--mcap", s(&x)]));
    assert!(err.contains("--save and --mcap are the same file"), "{err}");
    assert!(!x.exists());
    let rec = recording(dir.path());
    let before = std::fs::read(&rec).unwrap();
    let err = fails(&["trace", s(&rec), "--svg", s(&rec)]);
    assert!(
        err.contains("the recording and --svg are the same file"),
        "{err}"
    );
    // Another spelling of the same file is the same file.
    let other = dir.path().join(".").join("rec.mcap");
    let err = fails(&["trace", s(&rec), "--svg", s(&other)]);
    assert!(err.contains("the same file"), "{err}");
    assert_eq!(
        std::fs::read(&rec).unwrap(),
        before,
        "the recording changed"
    );
    let err = fails(&["run", "--runs", "1", "--trace", s(&x), "--mcap", s(&x)]);
    assert!(
        err.contains("--trace and --mcap are the same file"),
        "{err}"
    );
    let model = model(dir.path());
    let err = fails(&["inspect", s(&model), "--svg", s(&model)]);
    assert!(
        err.contains("the model and --svg are the same file"),
        "{err}"
    );
    let err = fails(&[
        "run",
        "--controller",
        "model",
        "--model",
        s(&model),
        "--trace",
        s(&model),
    ]);
    assert!(
        err.contains("--model and --trace are the same file"),
        "{err}"
    );
    let saved = std::fs::read(&model).unwrap();
    let control = |extra: &[&str]| {
        let mut args = words_then(
            "control --robot sim --controller model --model",
            &[s(&model), "--cycles", "5"],
        );
        args.extend_from_slice(extra);
        fails(&args)
    };
    let err = control(&["--mcap", s(&model)]);
    assert!(
        err.contains("--model and --mcap are the same file"),
        "{err}"
    );
    let err = control(&["--learn", "--save", s(&x), "--mcap", s(&x)]);
    assert!(err.contains("--save and --mcap are the same file"), "{err}");
    assert_eq!(std::fs::read(&model).unwrap(), saved, "the model changed");
    assert!(!x.exists());
    let out = dir.path().join("figures");
    std::fs::create_dir(&out).unwrap();
    let csv = out.join("l_plus.svg");
    let err = fails(&["compare", "--runs", "1", "--out", s(&out), "--csv", s(&csv)]);
    assert!(err.contains("are the same file"), "{err}");
}

#[test]
fn output_paths_are_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let nodir = dir.path().join("nodir/x");
    let err = fails(&train_args(&["--save", s(&nodir)]));
    assert!(err.contains("nodir does not exist"), "{err}");
    assert!(!err.contains("training"), "{err}");
    let file = dir.path().join("existing");
    std::fs::write(&file, b"x").unwrap();
    let err = fails(&["compare", "--runs", "1", "--out", s(&file)]);
    assert!(err.contains("is a regular file, not a directory"), "{err}");
    let err = fails(&["compare", "--runs", "1", "--csv", s(&nodir)]);
    assert!(err.contains("cannot write --csv"), "{err}");
    let err = fails(&["run", "--trace", "/dev/null"]);
    assert!(err.contains("is a character device"), "{err}");
    let err = fails(&["sensor-response", "--svg", s(&nodir)]);
    assert!(err.contains("nodir does not exist"), "{err}");
}

#[test]
fn an_unwritable_directory_is_refused_before_the_work() {
    // As root, permission bits do not stop a write: a read-only mount does.
    let (place, _mount);
    if nix_is_root() {
        let Some(fs) = Tmpfs::mount("ro,size=64k") else {
            return;
        };
        place = fs.path().to_path_buf();
        _mount = Some(fs);
    } else {
        let dir = tempfile::tempdir().unwrap();
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o555)).unwrap();
        place = dir.path().to_path_buf();
        _mount = None;
        std::mem::forget(dir);
    }
    let csv = place.join("rows.csv");
    let err = fails(&["compare", "--runs", "1", "--csv", s(&csv)]);
    assert!(
        err.contains("cannot create a file in its directory"),
        "{err}"
    );
    let err = fails(&train_args(&["--save", s(&place.join("m.kmodel"))]));
    assert!(
        err.contains("cannot create a file in its directory"),
        "{err}"
    );
}

fn nix_is_root() -> bool {
    let out = Command::new("id").arg("-u").output().unwrap();
    String::from_utf8_lossy(&out.stdout).trim() == "0"
}

#[test]
fn save_refuses_special_files_follows_links_keeps_the_mode_and_cleans_stale_temporaries() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&train_args(&["--save", "."]));
    assert!(err.contains("its last part `.` names a directory"), "{err}");
    let err = fails(&train_args(&["--save", s(dir.path())]));
    assert!(
        err.contains(": is a directory, not a regular file"),
        "{err}"
    );
    let err = fails(&train_args(&["--save", "/dev/null"]));
    assert!(err.contains("/dev/null: is a character device"), "{err}");
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());

    let target = dir.path().join("real.kmodel");
    std::fs::write(&target, b"old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.kmodel");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let stale = dir.path().join(format!(".real.kmodel.tmp-{dead}"));
    std::fs::write(&stale, b"half a model").unwrap();

    ok(&train_args(&["--save", s(&link)]));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(std::fs::read(&target).unwrap().starts_with(b"KHEPMODL"));
    let mode = std::fs::metadata(&target).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640, "the mode was reset");
    assert!(!stale.exists(), "the dead writer's temporary stays");
}

/// Runs `args` and fails the test if it has not ended after a minute (a blocked open).
fn ends(args: &[&str]) -> Output {
    let child = Command::new(KHEPERA)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let started = Instant::now();
    let watchdog = std::thread::spawn(move || {
        while started.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(100));
            if !Path::new(&format!("/proc/{pid}")).exists() {
                return false;
            }
        }
        let _ = Command::new("kill").arg(pid.to_string()).status();
        true
    });
    let out = child.wait_with_output().unwrap();
    assert!(!watchdog.join().unwrap(), "khepera {args:?} blocked");
    out
}

#[test]
fn inputs_that_are_not_regular_files_are_refused_without_reading() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let svg = dir.path().join("out.svg");
    for input in ["/dev/zero", s(&fifo)] {
        let kind = if input == "/dev/zero" {
            "is a character device, not a regular file"
        } else {
            "is a FIFO (named pipe), not a regular file"
        };
        for args in [
            vec!["run", "--arena", input],
            vec!["trace", input, "--svg", s(&svg)],
            vec!["inspect", input],
            vec!["run", "--controller", "model", "--model", input],
        ] {
            let out = ends(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{args:?}");
            assert!(
                stderr.contains(&format!("{input}: {kind}")),
                "{args:?}: {stderr}"
            );
        }
    }
}

#[test]
fn inputs_over_their_limit_are_refused_without_reading() {
    let dir = tempfile::tempdir().unwrap();
    // Sparse files: their size is checked before anything is read.
    let big = |name: &str, len: u64| {
        let path = dir.path().join(name);
        std::fs::File::create(&path).unwrap().set_len(len).unwrap();
        path
    };
    let model = big("big.kmodel", (16 << 20) + 1);
    let err = fails(&["inspect", s(&model)]);
    assert!(
        err.contains("larger than the 16 MiB limit for a model file"),
        "{err}"
    );
    let rec = big("big.mcap", (512 << 20) + 1);
    let err = fails(&["trace", s(&rec), "--svg", s(&dir.path().join("x.svg"))]);
    assert!(
        err.contains("larger than the 512 MiB limit for a recording"),
        "{err}"
    );
    let arena = big("big.toml", (4 << 20) + 1);
    let err = fails(&["run", "--arena", s(&arena)]);
    assert!(
        err.contains("larger than the 4 MiB limit for an arena file"),
        "{err}"
    );
}

#[test]
fn damaged_and_truncated_recordings_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let rec = recording(dir.path());
    let bytes = std::fs::read(&rec).unwrap();
    let svg = dir.path().join("x.svg");
    let err = ok(&["trace", s(&rec), "--svg", s(&svg)]);
    assert!(err.contains("trace of 101 poses written"), "{err}");
    let cut = dir.path().join("cut.mcap");
    for len in [5, 100, 300] {
        std::fs::write(&cut, &bytes[..len]).unwrap();
        let err = fails(&["trace", s(&cut), "--svg", s(&svg)]);
        assert!(err.contains("truncated: the file ends"), "{len}: {err}");
    }
    let flipped = dir.path().join("flipped.mcap");
    for at in [200, bytes.len() / 3, bytes.len() / 2, bytes.len() - 100] {
        let mut bad = bytes.clone();
        bad[at] ^= 0x04;
        std::fs::write(&flipped, &bad).unwrap();
        let err = fails(&["trace", s(&flipped), "--svg", s(&svg)]);
        assert!(err.contains("damaged "), "byte {at}: {err}");
    }
}

#[test]
fn unclear_errors_are_clear() {
    let err = fails(&["compare", "--learners", "all,som"]);
    assert!(err.contains("`all` stands alone"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let arena = dir.path().join("huge.toml");
    std::fs::write(
        &arena,
        "[walls]\nsize = [1e300, 1e300]\n[[start]]\nx = 1\ny = 1\n",
    )
    .unwrap();
    let err = fails(&["run", "--arena", s(&arena)]);
    assert!(
        err.contains("huge.toml:2: 1e300 mm is out of range"),
        "{err}"
    );
    let max = u64::MAX.to_string();
    for args in [
        vec!["run", "--seed", &max, "--runs", "2"],
        vec!["train", "--learner", "som", "--seed", &max, "--runs", "2"],
        vec!["compare", "--seed", &max, "--runs", "2"],
    ] {
        let err = fails(&args);
        assert!(
            err.contains("invalid setting `seed`")
                && err.contains("seed must be at most 18446744073709551614"),
            "{args:?}: {err}"
        );
    }
    // The top of the range itself is fine for one run.
    ok(&["run", "--seed", &max, "--runs", "1", "--steps", "10"]);
}
