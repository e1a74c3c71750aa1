//! `khepera trace`: the path of a recording over its arena; and the `--mcap` recordings of
//! `run` and `train`.
//!
//! A recording holds the first run of a command (its seed), recorded as it runs: the experiment
//! loop shows every step to a [`khepera_record::replay::RecordingObserver`].

use std::path::Path;

use anyhow::{Context, bail};
use khepera_lab::experiment::RunConfig;
use khepera_record::live::Live;
use khepera_record::{
    CommandSettings, LiveOptions, Recorder, Recording, RecordingInfo, RunDescription,
};

use crate::args::TraceArgs;
use crate::output;

/// The program's version, as written in recordings.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Opens the recording of the run `config` describes, made by `command`: the metadata holds
/// the full configuration ([`RunDescription::of_run`]) and `note`.
pub fn open_recorder(
    path: &Path,
    config: &RunConfig,
    note: &str,
    command: CommandSettings,
) -> anyhow::Result<Recorder> {
    open_outputs(Some(path), None, config, note, command)
}

/// Opens the recording into `path`, the live view `live`, or both (one of them at least).
pub fn open_outputs(
    path: Option<&Path>,
    live: Option<&LiveOptions>,
    config: &RunConfig,
    note: &str,
    command: CommandSettings,
) -> anyhow::Result<Recorder> {
    let full = RunDescription::of_run(config, command);
    let info = RecordingInfo {
        arena: &config.arena,
        sim: &config.sim,
        config: &full,
        version: VERSION,
        note,
    };
    recorder_of(path, live, &info)
}

/// The recorder of `info` writing to `path` and/or serving `live` (at least one), its live
/// address noted on stderr. The port is bound before the file is created, so that a busy port
/// leaves no file behind; the file is written as `NAME.partial` (said on stderr) and renamed
/// over `NAME` once [`finish_partial`] and the rest of the work have succeeded.
pub fn recorder_of(
    path: Option<&Path>,
    live: Option<&LiveOptions>,
    info: &RecordingInfo<'_>,
) -> anyhow::Result<Recorder> {
    let recorder = match (path, live) {
        (Some(path), live) => {
            let view = live.map(|l| Live::start(info, l)).transpose()?;
            let mut recorder = Recorder::create(path, info)
                .with_context(|| format!("cannot record to {}", path.display()))?;
            if let Some(view) = view {
                recorder.attach_live(view);
            }
            if let Some(partial) = recorder.partial_path() {
                output::note(&format!(
                    "recording into {} (renamed to {} when the run completes; a killed run \
                     leaves it, readable up to its last complete chunk)",
                    partial.display(),
                    path.display()
                ))?;
            }
            recorder
        }
        (None, Some(live)) => Recorder::live_only(info, live)?,
        (None, None) => bail!("neither --mcap nor --live"),
    };
    if let (Some(port), Some(live)) = (recorder.live_port(), live) {
        live_note(&live.host, port)?;
    }
    Ok(recorder)
}

/// Says where the live view is served (on stderr, before the run starts).
pub fn live_note(host: &str, port: u16) -> anyhow::Result<()> {
    output::note(&format!(
        "live view on ws://{host}:{port} (Foxglove: Open connection, Foxglove WebSocket)"
    ))
}

/// Completes a recording opened by [`open_outputs`] (its summary and footer, when there is a
/// file; the live view stops), but for the rename over the output, left to the caller (once
/// every other output is written): the finished recording, in its partial file.
pub fn finish_partial(
    recorder: Recorder,
    path: Option<&Path>,
) -> anyhow::Result<Option<khepera_files::PartialFile>> {
    let what = path.map_or("the live view".to_string(), |p| p.display().to_string());
    let (_, partial) = recorder
        .finish_partial()
        .with_context(|| format!("cannot finish {what}"))?;
    Ok(partial)
}

/// Draws the recorded path over the recorded arena.
pub fn execute(args: TraceArgs) -> anyhow::Result<()> {
    super::outputs::file("--svg", &args.svg)?;
    super::outputs::distinct(
        &[("the recording", &args.recording)],
        &[("--svg", &args.svg)],
    )?;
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
    khepera_plot::trace_svg::write_trace(&args.svg, &recording.arena, poses, &title)?;
    if !recording.complete {
        let end = match &recording.torn {
            Some(reason) => format!("it ends inside a record ({reason})"),
            None => "it ends after a complete chunk".to_string(),
        };
        output::note(&format!(
            "the recording lacks its summary (its writer was killed mid-run, or is still \
             writing): {end}; read up to its last complete chunk, {} control steps",
            recording.steps()
        ))?;
    }
    for (phase, moves) in &recording.reflex {
        output::note(&format!(
            "{phase}: the reflex chose {:.1} % of the avoidance moves ({} of {})",
            100.0 * moves.share(),
            moves.reflex,
            moves.avoidance
        ))?;
    }
    output::note(&format!(
        "trace of {} poses written to {}",
        poses.len(),
        args.svg.display()
    ))?;
    Ok(())
}
