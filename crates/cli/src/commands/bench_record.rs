//! `khepera bench-record`: what recording costs, plain runs against recorded runs of the
//! Braitenberg vehicle in `a4`, in wall time and in CPU time.
//!
//! The criterion bench `record` measures the wall time; this command also splits the CPU
//! time between the control loop (this thread) and the recorder's writer thread (the rest of
//! the process), which is what bounds the wall time on a machine with few cores.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context;
use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_lab::runs::run_controller;
use khepera_lab::stats::quantile;
use khepera_record::replay::record_controller;
use khepera_record::{CommandSettings, RecordSummary};
use khepera_sim::Arena;
use nix::sys::resource::{UsageWho, getrusage};

use crate::args::BenchRecordArgs;
use crate::output;

/// The project's target: a recorded run takes at most this many times the plain run.
const TARGET: f64 = 2.0;

/// CPU time used so far by `who` (user + system).
fn cpu(who: UsageWho) -> anyhow::Result<Duration> {
    let usage = getrusage(who).context("getrusage")?;
    let seconds = |t: nix::sys::time::TimeVal| {
        Duration::from_secs(t.tv_sec().max(0).unsigned_abs())
            + Duration::from_micros(t.tv_usec().max(0).unsigned_abs())
    };
    Ok(seconds(usage.user_time()) + seconds(usage.system_time()))
}

/// CPU time used so far by this thread, where the system reports a thread's own (Linux).
#[cfg(target_os = "linux")]
fn thread_cpu() -> anyhow::Result<Option<Duration>> {
    cpu(UsageWho::RUSAGE_THREAD).map(Some)
}

/// CPU time used so far by this thread, where the system reports a thread's own (not here).
#[cfg(not(target_os = "linux"))]
fn thread_cpu() -> anyhow::Result<Option<Duration>> {
    Ok(None)
}

/// One timed run.
#[derive(Debug, Clone, Copy)]
struct Timing {
    wall: Duration,
    /// CPU of the whole process: the control loop and the writer thread.
    process_cpu: Duration,
    /// CPU of this thread, the control loop (Linux only).
    loop_cpu: Option<Duration>,
}

fn timed<T>(run: impl FnOnce() -> anyhow::Result<T>) -> anyhow::Result<(Timing, T)> {
    let (loop_start, process_start) = (thread_cpu()?, cpu(UsageWho::RUSAGE_SELF)?);
    let start = Instant::now();
    let value = run()?;
    let wall = start.elapsed();
    let timing = Timing {
        wall,
        process_cpu: cpu(UsageWho::RUSAGE_SELF)?.saturating_sub(process_start),
        loop_cpu: thread_cpu()?
            .zip(loop_start)
            .map(|(end, start)| end.saturating_sub(start)),
    };
    Ok((timing, value))
}

fn plain(config: &RunConfig, steps: u32) -> anyhow::Result<()> {
    let mut controller = ControllerKind::Braitenberg.build(config.seed);
    run_controller(config, steps, controller.as_mut(), &mut ())?;
    Ok(())
}

/// The parts of a recorded run on the control thread, in order.
const PARTS: [&str; 4] = [
    "open (the file, its metadata and scene)",
    "steps (the run, each step copied into a batch)",
    "close (the last batch handed over, the writer thread joined)",
    "commit (the file synced to disk and renamed)",
];

/// A part's wall time and this thread's CPU time (Linux only).
type Part = (Duration, Option<Duration>);

/// The run recorded as `khepera run --mcap` records it, `finish` (the writer thread joined,
/// the file complete, synced and renamed) included, and the time of each of its [`PARTS`] on
/// this thread.
fn recorded(
    config: &RunConfig,
    steps: u32,
    path: &Path,
) -> anyhow::Result<(RecordSummary, [Part; 4])> {
    let mut marks = vec![(Instant::now(), thread_cpu()?)];
    let mut mark = || -> anyhow::Result<()> {
        marks.push((Instant::now(), thread_cpu()?));
        Ok(())
    };
    let note = format!("bench-record: the Braitenberg vehicle, {steps} steps");
    let mut recorder =
        super::trace::open_recorder(path, config, &note, CommandSettings::BenchRecord { steps })?;
    mark()?;
    let mut controller = ControllerKind::Braitenberg.build(config.seed);
    record_controller(
        config,
        steps,
        controller.as_mut(),
        "braitenberg",
        &mut recorder,
    )?;
    mark()?;
    let (summary, partial) = recorder
        .finish_partial()
        .with_context(|| format!("cannot finish {}", path.display()))?;
    mark()?;
    if let Some(partial) = partial {
        partial.commit()?;
    }
    mark()?;
    let parts = std::array::from_fn(|k| {
        let ((t0, c0), (t1, c1)) = (marks[k], marks[k + 1]);
        (t1 - t0, c1.zip(c0).map(|(b, a)| b.saturating_sub(a)))
    });
    Ok((summary, parts))
}

/// The median of `values` (the mean of the middle two for an even count).
fn median(values: impl Iterator<Item = Duration>) -> Duration {
    let seconds: Vec<Option<f64>> = values.map(|d| Some(d.as_secs_f64())).collect();
    Duration::from_secs_f64(quantile(&seconds, 0.5).unwrap_or(0.0))
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}

fn ratio(a: Duration, b: Duration) -> f64 {
    a.as_secs_f64() / b.as_secs_f64().max(f64::MIN_POSITIVE)
}

/// Times `args.repeats` plain and recorded runs, alternately, and prints the medians.
pub fn execute(args: BenchRecordArgs) -> anyhow::Result<()> {
    let config = RunConfig::new(Arena::resolve("a4")?, 1);
    let (path, temporary) = match &args.keep {
        Some(path) => {
            super::outputs::file("--keep", path)?;
            (path.clone(), false)
        }
        None => (
            std::env::temp_dir().join(format!("khepera-bench-record-{}.mcap", std::process::id())),
            true,
        ),
    };
    let result = measure(&config, &args, &path);
    if temporary {
        // The recording only served the measurement; a missing file is not an error.
        let _ = std::fs::remove_file(&path);
    }
    let report = result?;
    output::print(&report)?;
    Ok(())
}

fn measure(config: &RunConfig, args: &BenchRecordArgs, path: &Path) -> anyhow::Result<String> {
    let steps = args.steps;
    // One untimed run of each, so that page faults and lazy initialisation are not timed.
    plain(config, steps)?;
    recorded(config, steps, path)?;
    let mut plain_runs = Vec::new();
    let mut recorded_runs = Vec::new();
    let mut summary = None;
    let mut parts = Vec::new();
    for _ in 0..args.repeats {
        plain_runs.push(timed(|| plain(config, steps))?.0);
        let (timing, (s, p)) = timed(|| recorded(config, steps, path))?;
        recorded_runs.push(timing);
        summary = Some(s);
        parts.push(p);
    }
    let bytes = std::fs::metadata(path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .len();
    let pick = |runs: &[Timing], f: fn(&Timing) -> Duration| median(runs.iter().map(f));
    let plain_wall = pick(&plain_runs, |t| t.wall);
    // A plain run has one thread: the process's CPU is the control loop's.
    let plain_cpu = pick(&plain_runs, |t| t.process_cpu);
    let wall = pick(&recorded_runs, |t| t.wall);
    let process = pick(&recorded_runs, |t| t.process_cpu);
    let split: Option<Vec<(Duration, Duration)>> = recorded_runs
        .iter()
        .map(|t| t.loop_cpu.map(|l| (l, t.process_cpu.saturating_sub(l))))
        .collect();
    let split = split.map(|s| {
        (
            median(s.iter().map(|&(l, _)| l)),
            median(s.iter().map(|&(_, w)| w)),
        )
    });
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let floor = process / u32::try_from(cores).unwrap_or(u32::MAX);
    let wall_ratio = ratio(wall, plain_wall);
    let verdict = if wall_ratio <= TARGET {
        "met"
    } else {
        "missed"
    };
    let mut text = format!(
        "the Braitenberg vehicle in a4, {steps} control steps, {} plain and {} recorded runs \
         (alternating); medians\n",
        args.repeats, args.repeats
    );
    text.push_str(&format!(
        "  plain run     {:>10} wall  {:>10} CPU\n",
        ms(plain_wall),
        ms(plain_cpu)
    ));
    text.push_str(&format!(
        "  recorded run  {:>10} wall  {:>10} CPU{}\n",
        ms(wall),
        ms(process),
        split.map_or_else(
            || " (the split per thread needs Linux)".to_string(),
            |(control_loop, writer)| format!(
                ": control loop {}, writer thread {}",
                ms(control_loop),
                ms(writer)
            )
        )
    ));
    text.push_str(&format!(
        "  recorded / plain: {wall_ratio:.1}x wall (target: at most {TARGET}x, {verdict}), {:.1}x \
         CPU\n",
        ratio(process, plain_cpu)
    ));
    text.push_str(&format!(
        "  on {cores} core(s) the wall time of a recorded run cannot fall below its CPU time / \
         {cores}: {} ({:.1}x the plain run)",
        ms(floor),
        ratio(floor, plain_wall)
    ));
    if let Some((_, writer)) = split {
        text.push_str(&format!(
            "; nor below the writer thread's {} ({:.1}x)",
            ms(writer),
            ratio(writer, plain_wall)
        ));
    }
    text.push('\n');
    text.push_str("  the recorded run's control thread, part by part (wall / CPU):\n");
    for (k, name) in PARTS.iter().enumerate() {
        let part_wall = median(parts.iter().map(|p| p[k].0));
        let part_cpu: Option<Vec<Duration>> = parts.iter().map(|p| p[k].1).collect();
        text.push_str(&format!(
            "    {:>10} / {:>10}  {name}\n",
            ms(part_wall),
            part_cpu.map_or_else(|| "-".to_string(), |c| ms(median(c.into_iter())))
        ));
    }
    if let Some(s) = summary {
        text.push_str(&format!(
            "  the recording: {} messages, {bytes} bytes ({:.1} messages, {:.0} bytes per step)",
            s.messages,
            s.messages as f64 / f64::from(steps),
            bytes as f64 / f64::from(steps)
        ));
    }
    Ok(text)
}
