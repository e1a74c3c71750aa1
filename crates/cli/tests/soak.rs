//! Guards that `khepera run` and `khepera train` keep flat memory in the run's length: the peak
//! resident set size of a run ten times longer is about the same. (One test in its own binary:
//! the peak is read with `getrusage(RUSAGE_CHILDREN)`, the largest of this process's waited-for
//! children, so no other test may spawn one meanwhile.) `SOAK_RUN_STEPS` sets the shorter
//! run's control steps (`scripts/soak.sh` runs it longer, in release).

mod common;

use nix::sys::resource::{UsageWho, getrusage};

/// The largest peak resident set size of the children waited for so far, kB.
fn children_peak_kb() -> i64 {
    getrusage(UsageWho::RUSAGE_CHILDREN)
        .expect("getrusage")
        .max_rss()
}

/// Runs `khepera args` to its end; the largest child peak after it, kB.
fn peak_after(args: &[String]) -> i64 {
    common::succeeds(&args.iter().map(String::as_str).collect::<Vec<_>>());
    children_peak_kb()
}

#[test]
fn memory_is_flat_in_the_length_of_a_run_and_of_a_training() {
    let n: u64 = std::env::var("SOAK_RUN_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40_000);
    // `line` and then `n`.
    let with = |line: &str, n: u64| -> Vec<String> {
        common::words(line)
            .into_iter()
            .map(str::to_owned)
            .chain([n.to_string()])
            .collect()
    };
    let run = |steps: u64| with("run --runs 1 --controller random --steps", steps);
    let train = |moves: u64| {
        with(
            "train --learner qtable --runs 1 --test-moves 10 --iterations",
            moves,
        )
    };
    // The short ones first: a later, longer one can only raise the largest peak.
    let short = peak_after(&run(n)).max(peak_after(&train(n / 2)));
    let long = peak_after(&run(10 * n)).max(peak_after(&train(10 * n / 2)));
    // A run that kept 16 bytes a step would add megabytes here (9n steps, most of them
    // avoidance moves under the random controller).
    let kept_per_step_kb = 9 * n as i64 * 16 / 2 / 1024;
    println!(
        "soak: peak RSS {short} kB for {n} steps, {long} kB for {} steps (16 bytes a step would \
         add about {kept_per_step_kb} kB)",
        10 * n
    );
    assert!(
        long - short < 1_024,
        "memory grows with the run: {short} kB for {n} steps, {long} kB for {} steps",
        10 * n
    );
}
