//! `khepera trace`: the path of a recording over its arena; and the `--mcap` recordings of
//! `run` and `train`.
//!
//! A recording holds the first run of a command (its seed), run again step by step through a
//! session with the recorder attached ([`khepera_record::replay`]). Runs are deterministic per
//! seed, so the recording is bit-identical to that run: the replayed result is checked against
//! the run's before the file is finished.

use std::path::Path;

use anyhow::{Context, bail};
use khepera_lab::experiment::{RunConfig, RunResult, TrainConfig, TrainResult};
use khepera_lab::learners::LearnerKind;
use khepera_record::replay::{record_controller, record_training};
use khepera_record::{Recorder, Recording, RecordingInfo};
use qlearn::Controller;
use serde_json::json;

use crate::args::TraceArgs;
use crate::output;

/// The program's version, as written in recordings.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The full configuration of a run, for the metadata: `extra` (the command's own settings)
/// plus the simulator, the arbitration and the reinforcement function.
fn full_config(config: &RunConfig, extra: serde_json::Value) -> serde_json::Value {
    let mut value = json!({
        "arena": config.arena.name,
        "seed": config.seed,
        "sim": config.sim,
        "arbiter": config.arbiter,
        "reward": config.reward,
    });
    if let (Some(map), serde_json::Value::Object(extra)) = (value.as_object_mut(), extra) {
        map.extend(extra);
    }
    value
}

/// Records `controller` (named `name`) in `config` for `steps` steps into `path`; returns the
/// run, for [`check_same`] against the same seed's run.
pub fn record_run(
    path: &Path,
    config: &RunConfig,
    steps: u32,
    controller: &mut dyn Controller,
    name: &str,
    extra: serde_json::Value,
) -> anyhow::Result<RunResult> {
    let full = full_config(config, extra);
    let note = format!(
        "khepera run: the first run (seed {}), {steps} control steps, bit-identical to it",
        config.seed
    );
    let info = info(config, &full, "run", &note);
    let mut recorder = Recorder::create(path, &info).context("cannot record")?;
    let got = record_controller(config, steps, controller, name, &mut recorder)?;
    recorder
        .finish()
        .with_context(|| format!("cannot finish {}", path.display()))?;
    Ok(got)
}

/// Fails unless the recorded run ended with the same indicators as the run.
pub fn check_same(recorded: &RunResult, run: &RunResult) -> anyhow::Result<()> {
    if recorded.indicators != run.indicators {
        bail!(
            "the recorded run (seed {}) differs from the run: not deterministic?",
            run.seed
        );
    }
    Ok(())
}

/// Records the training of a fresh `kind` learner in `config` into `path`, and checks it
/// reproduces `expected` (the same seed's training).
pub fn record_train(
    path: &Path,
    config: &RunConfig,
    kind: LearnerKind,
    train: &TrainConfig,
    expected: &TrainResult,
    extra: serde_json::Value,
) -> anyhow::Result<()> {
    let full = full_config(config, extra);
    let note = format!(
        "khepera train: the first run (seed {}), {} learning moves then {} test moves, bit-identical to it",
        config.seed, train.iterations, train.test_moves
    );
    let info = info(config, &full, "train", &note);
    let mut recorder = Recorder::create(path, &info).context("cannot record")?;
    let mut learner = kind.build(config.seed, train.iterations);
    let got = record_training(config, &mut learner, train, kind.name(), &mut recorder)?;
    recorder
        .finish()
        .with_context(|| format!("cannot finish {}", path.display()))?;
    if got.learning.indicators != expected.learning.indicators
        || got.test.indicators != expected.test.indicators
    {
        bail!(
            "the recorded training (seed {}) differs from the run: not deterministic?",
            config.seed
        );
    }
    Ok(())
}

fn info<'a>(
    config: &'a RunConfig,
    full: &'a serde_json::Value,
    command: &'a str,
    note: &'a str,
) -> RecordingInfo<'a> {
    RecordingInfo {
        arena: &config.arena,
        sim: &config.sim,
        config: full,
        seed: config.seed,
        version: VERSION,
        command,
        note,
    }
}

/// Draws the recorded path over the recorded arena.
pub fn execute(args: TraceArgs) -> anyhow::Result<()> {
    let recording = Recording::open(&args.recording)
        .with_context(|| format!("cannot read the recording {}", args.recording.display()))?;
    if recording.poses.is_empty() {
        bail!("{} holds no pose", args.recording.display());
    }
    let n = args
        .max_poses
        .unwrap_or(usize::MAX)
        .min(recording.poses.len());
    let poses = &recording.poses[..n];
    let what = recording
        .metadata
        .get("command")
        .map_or("recording", String::as_str);
    let seed = recording
        .seed()
        .map_or_else(|| "?".to_string(), |s| s.to_string());
    let title = format!(
        "{what} in {}: {} steps, seed {seed} (recorded)",
        recording.arena.name,
        poses.len().saturating_sub(1)
    );
    khepera_lab::trace_svg::write_trace(&args.svg, &recording.arena, poses, &title)?;
    if let Some(reason) = &recording.torn {
        output::note(&format!(
            "the recording is torn ({reason}): read up to its last complete chunk"
        ));
    }
    output::note(&format!(
        "trace of {} poses written to {}",
        poses.len(),
        args.svg.display()
    ));
    Ok(())
}
