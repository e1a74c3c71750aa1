//! The cost of recording: the Braitenberg vehicle in `a4` for N control steps, without and with
//! an MCAP recording (to a file, and to memory without compression to separate the compression
//! and I/O costs from the protobuf encoding), and with a live view served (the Foxglove WebSocket
//! server) but no client connected, which should cost nothing measurable. A recorded iteration is the whole recording: the recorder
//! created, the run, and `finish` (the writer thread joined, the file complete).
//!
//! The figures are wall time: the recorder's writer thread encodes, compresses and writes on
//! the second core while the control loop runs, so a recorded run costs more CPU time than its
//! wall time shows (docs/PERFORMANCE.md gives both).
//!
//! Target: a recorded run takes at most twice as long as the run (docs/PERFORMANCE.md says
//! where it stands).
//!
//! The last bench is zstd level 1 alone, one call per chunk with one reused context (no MCAP
//! framing, no encoding, no I/O), on the chunks of the uncompressed recording of the same run:
//! what the bulk compression of those bytes costs, against the streaming compression through
//! the MCAP writer (recordings take zstd chunks on request).

use std::hint::black_box;
use std::io::{Cursor, Seek, Write};

use criterion::{Criterion, criterion_group, criterion_main};
use khepera_lab::experiment::{ControllerKind, RunConfig, RunResult};
use khepera_lab::runs::run_controller;
use khepera_record::replay::record_controller;
use khepera_record::{
    CommandSettings, Compression, LiveOptions, RecordOptions, Recorder, RecordingInfo,
    RunDescription,
};
use khepera_sim::Arena;

/// Control steps per run.
const STEPS: u32 = 5_000;

fn config() -> RunConfig {
    RunConfig::new(Arena::resolve("a4").expect("built-in arena"), 1)
}

fn info<'a>(config: &'a RunConfig, description: &'a RunDescription) -> RecordingInfo<'a> {
    RecordingInfo {
        arena: &config.arena,
        sim: &config.sim,
        config: description,
        version: "bench",
        note: "bench",
    }
}

/// The Braitenberg run recorded into `recorder`, the file completed (`finish`) before it returns.
fn recorded_run<W: Write + Seek + Send + 'static>(
    config: &RunConfig,
    mut recorder: Recorder<W>,
) -> RunResult {
    let mut controller = ControllerKind::Braitenberg.build(1);
    let result = record_controller(
        config,
        STEPS,
        controller.as_mut(),
        "braitenberg",
        &mut recorder,
    )
    .expect("recorded run");
    recorder.finish().expect("finish");
    result
}

fn bench(c: &mut Criterion) {
    let config = config();
    let json = RunDescription::of_run(&config, CommandSettings::BenchRecord { steps: STEPS });
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("bench.mcap");
    let mut group = c.benchmark_group(format!("braitenberg in a4, {STEPS} steps"));
    group.sample_size(10);
    group.bench_function("run", |b| {
        b.iter(|| {
            let mut controller = ControllerKind::Braitenberg.build(1);
            black_box(run_controller(&config, STEPS, controller.as_mut(), &mut ()).expect("run"))
        })
    });
    group.bench_function("run recorded to a file (lz4)", |b| {
        b.iter(|| {
            let recorder = Recorder::create(&path, &info(&config, &json)).expect("recorder");
            black_box(recorded_run(&config, recorder))
        })
    });
    group.bench_function("run recorded to memory, uncompressed", |b| {
        let options = RecordOptions {
            compression: Compression::None,
            ..RecordOptions::default()
        };
        b.iter(|| {
            let out = Cursor::new(Vec::with_capacity(8 << 20));
            let recorder = Recorder::new(out, &info(&config, &json), options).expect("recorder");
            black_box(recorded_run(&config, recorder))
        })
    });
    // The server is started once (binding the port and its threads is a fixed cost of a
    // run, about a millisecond, not a per-step one); each iteration runs through it.
    group.bench_function("run with a live view, no client", |b| {
        let live = LiveOptions {
            port: 0,
            ..LiveOptions::default()
        };
        let mut recorder = Recorder::live_only(&info(&config, &json), &live).expect("live view");
        b.iter(|| {
            let mut controller = ControllerKind::Braitenberg.build(1);
            black_box(
                record_controller(
                    &config,
                    STEPS,
                    controller.as_mut(),
                    "braitenberg",
                    &mut recorder,
                )
                .expect("live run"),
            )
        });
        recorder.finish().expect("finish");
    });
    let chunks = uncompressed_chunks(&config, &json);
    let bytes: usize = chunks.iter().map(Vec::len).sum();
    eprintln!(
        "the run's chunks: {} chunks, {bytes} bytes uncompressed, {:.0} bytes per step",
        chunks.len(),
        bytes as f64 / f64::from(STEPS)
    );
    group.bench_function("zstd level 1 alone, on the recording's chunks", |b| {
        let mut compressor = zstd::bulk::Compressor::new(1).expect("zstd context");
        b.iter(|| {
            let compressed: usize = chunks
                .iter()
                .map(|chunk| compressor.compress(chunk).expect("compress").len())
                .sum();
            black_box(compressed)
        })
    });
    group.finish();
}

/// The uncompressed contents of every chunk of the run recorded without compression: the bytes
/// a recorder of these messages has to compress.
fn uncompressed_chunks(config: &RunConfig, json: &RunDescription) -> Vec<Vec<u8>> {
    let options = RecordOptions {
        compression: Compression::None,
        ..RecordOptions::default()
    };
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("uncompressed.mcap");
    let recorder = Recorder::create_with(&path, &info(config, json), options).expect("recorder");
    recorded_run(config, recorder);
    let out = std::fs::read(&path).expect("the recording");
    mcap::read::LinearReader::new(&out)
        .expect("a complete recording")
        .filter_map(|record| match record.expect("a valid record") {
            mcap::records::Record::Chunk { data, .. } => Some(data.into_owned()),
            _ => None,
        })
        .collect()
}

criterion_group!(benches, bench);
criterion_main!(benches);
