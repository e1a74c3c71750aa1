//! Guards the recorder: a recorded run is the run (same result as the experiment functions),
//! the file reads back (arena, path, indicators, every channel), every message decodes by the
//! schema in the file, and a torn file (a killed writer) still reads up to its last completed chunk.

use std::collections::BTreeMap;
use std::path::Path;

use khepera_lab::experiment::{ControllerKind, RunConfig, TrainConfig};
use khepera_lab::learners::LearnerKind;
use khepera_lab::runs::{run_controller, train};
use khepera_record::read::{self, Recording};
use khepera_record::replay::{record_controller, record_training};
use khepera_record::{
    CommandSettings, Compression, RecordOptions, Recorder, RecordingInfo, RunDescription, topics,
};
use khepera_sim::Arena;
use serde_json::{Value, json};

fn info<'a>(
    arena: &'a Arena,
    config: &'a RunConfig,
    description: &'a RunDescription,
) -> RecordingInfo<'a> {
    RecordingInfo {
        arena,
        sim: &config.sim,
        config: description,
        version: "test",
        note: "a test recording",
    }
}

/// The description of a run of `config` recorded for `steps` steps.
fn describe(config: &RunConfig, steps: u32) -> RunDescription {
    RunDescription::of_run(config, CommandSettings::BenchRecord { steps })
}

/// Records `steps` steps of the `kind` controller seeded `seed`, run as `config`, to a finished
/// file at `path` whose metadata describes a run of `described` steps.
fn record_finished(
    path: &Path,
    config: &RunConfig,
    described: u32,
    steps: u32,
    kind: ControllerKind,
    seed: u64,
) {
    let json = describe(config, described);
    let mut recorder = Recorder::create(path, &info(&config.arena, config, &json)).unwrap();
    let mut controller = kind.build(seed);
    record_controller(
        config,
        steps,
        controller.as_mut(),
        kind.name(),
        &mut recorder,
    )
    .unwrap();
    recorder.finish().unwrap();
}

fn a4(seed: u64) -> RunConfig {
    let mut config = RunConfig::new(Arena::resolve("a4").unwrap(), seed);
    config.record_trace = true;
    config
}

#[test]
fn a_recorded_run_is_the_run_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let config = a4(3);
    let steps = 400;
    let expected = run_controller(
        &config,
        steps,
        ControllerKind::Braitenberg.build(3).as_mut(),
        &mut (),
    )
    .unwrap();
    let json = describe(&config, steps);
    let mut recorder = Recorder::create(&path, &info(&config.arena, &config, &json)).unwrap();
    let got = record_controller(
        &config,
        steps,
        ControllerKind::Braitenberg.build(3).as_mut(),
        "braitenberg",
        &mut recorder,
    )
    .unwrap();
    let summary = recorder.finish().unwrap();
    assert_eq!(
        got, expected,
        "the recorded run differs from run_controller's"
    );
    assert_eq!(summary.steps, u64::from(steps));
    let bytes = std::fs::read(&path).unwrap();
    let chunks = mcap::read::Summary::read(&bytes)
        .unwrap()
        .unwrap()
        .chunk_indexes
        .len();
    assert!(chunks > 1, "small chunks: {chunks} chunks");

    let rec = Recording::open(&path).unwrap();
    assert!(rec.complete && rec.torn.is_none());
    assert_eq!(rec.arena, config.arena);
    assert_eq!(rec.seed(), Some(3));
    assert_eq!(rec.metadata["version"], "test");
    assert_eq!(rec.metadata["command"], "bench-record");
    assert_eq!(rec.description().unwrap(), json);
    // The keys every recording has had, flat beside the command's own.
    let config: Value = serde_json::from_str(&rec.metadata["config"]).unwrap();
    assert_eq!(config["command"], "bench-record");
    assert_eq!(config["steps"], steps);
    assert_eq!(config["arena"], "a4");
    assert_eq!(config["seed"], 3);
    assert!(config["arbiter"]["detection_threshold"].as_f64().unwrap() > 0.0);
    let n = u64::from(steps);
    let mut want: BTreeMap<String, u64> = topics::ALL
        .iter()
        .map(|(t, _)| (t.to_string(), n))
        .collect();
    want.insert(topics::ARENA.into(), 1);
    // The robot placed at the start and every 5 steps (400 is a multiple: the last is one).
    for t in [topics::TF, topics::POSE] {
        want.insert(t.into(), 1 + n / 5);
    }
    // `/robot`: the body and the unlit rays at the start, then the rays when their levels change.
    let robot = rec.counts[topics::ROBOT];
    assert!((3..=n + 2).contains(&robot), "{robot} messages on /robot");
    want.insert(topics::ROBOT.into(), robot);
    assert_eq!(rec.counts, want);
    for (topic, schema) in topics::ALL {
        assert_eq!(rec.schemas[topic], schema);
    }
    assert_eq!(rec.poses.len(), expected.trace.len());
    for (a, b) in rec.poses.iter().zip(&expected.trace) {
        assert!(
            (a.x - b.x).abs() < 1e-3 && (a.y - b.y).abs() < 1e-3,
            "{a:?} vs {b:?}"
        );
    }
    let last = rec.indicators.unwrap();
    let i = expected.indicators;
    assert_eq!(
        (
            last.l_plus,
            last.l_minus,
            last.g,
            last.distance_mm,
            last.avoidance_moves,
            last.steps
        ),
        (
            i.l_plus(),
            i.l_minus(),
            i.g(),
            i.distance_mm,
            i.avoidance_moves,
            i.steps
        )
    );
    // Robot time: placed every 5 steps of 0.2 s, the last at steps × 0.2 s.
    let poses = read::messages(&path, topics::POSE).unwrap();
    let times: Vec<u64> = poses.iter().map(|(t, _)| *t).collect();
    let every: Vec<u64> = (0..=n).step_by(5).map(|k| k * 200_000_000).collect();
    assert_eq!(times, every);
    // Each placement is the step's pose on /step.
    for (time, msg) in &poses {
        let k = (time / 200_000_000) as usize;
        let x = msg["pose"]["position"]["x"].as_f64().unwrap();
        assert!(
            (x * 1000.0 - f64::from(rec.poses[k].x)).abs() < 1e-3,
            "{time}"
        );
    }
    // google.protobuf.Timestamp, in JSON: RFC 3339 (400 steps: 80 s).
    assert_eq!(n, 400);
    assert_eq!(
        poses.last().unwrap().1["timestamp"],
        json!("1970-01-01T00:01:20Z")
    );
}

#[test]
fn a_recorded_training_is_the_training() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("train.mcap");
    let config = a4(5);
    let tc = TrainConfig {
        iterations: 60,
        test_moves: 30,
        ..TrainConfig::default()
    };
    let expected = train(
        &config,
        &mut LearnerKind::Qtable.build(5, tc.iterations),
        &tc,
        &mut (),
    )
    .unwrap();
    let json = describe(&config, 0);
    let mut recorder = Recorder::create(&path, &info(&config.arena, &config, &json)).unwrap();
    let got = record_training(
        &config,
        &mut LearnerKind::Qtable.build(5, tc.iterations),
        &tc,
        "qtable",
        &mut recorder,
    )
    .unwrap();
    recorder.finish().unwrap();
    assert_eq!(got, expected, "the recorded training differs from train's");
    let rec = Recording::open(&path).unwrap();
    let last = rec.indicators.unwrap();
    assert_eq!(
        last.avoidance_moves,
        expected.test.indicators.avoidance_moves
    );
    assert_eq!(last.l_plus, expected.test.indicators.l_plus());
    let learner = read::messages(&path, topics::before_step::LEARNER).unwrap();
    let phases: Vec<&str> = learner
        .iter()
        .map(|(_, v)| v["phase"].as_str().unwrap())
        .collect();
    assert_eq!(phases.first(), Some(&"learning"));
    assert_eq!(phases.last(), Some(&"test"));
    assert_eq!(learner.last().unwrap().1["iterations"], json!(60));
    assert_eq!(learner.last().unwrap().1["name"], json!("qtable"));
}

#[test]
fn a_recorded_q_kohon_names_its_winning_neurone_and_its_q() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("som.mcap");
    let config = a4(3);
    let tc = TrainConfig {
        iterations: 40,
        test_moves: 20,
        ..TrainConfig::default()
    };
    let json = describe(&config, 0);
    let mut recorder = Recorder::create(&path, &info(&config.arena, &config, &json)).unwrap();
    let mut learner = LearnerKind::Som.build(3, tc.iterations);
    record_training(&config, &mut learner, &tc, "som", &mut recorder).unwrap();
    recorder.finish().unwrap();
    let messages = read::messages(&path, topics::before_step::LEARNER).unwrap();
    let units: Vec<u64> = messages
        .iter()
        .map(|(_, v)| v["unit"].as_u64().expect("Q-KOHON reports its neurone"))
        .collect();
    assert!(units.iter().all(|&u| u < 16), "16 neurones: {units:?}");
    assert!(
        units.iter().any(|&u| u != units[0]),
        "more than one neurone wins over a run"
    );
    // The test froze the map: the last message's Q is its neurone's Q weight now.
    let (_, last) = messages.last().unwrap();
    let q = learner.neuron_q_values().unwrap()[last["unit"].as_u64().unwrap() as usize];
    assert_eq!(last["q_value"].as_f64().unwrap() as f32, q);
}

#[test]
fn every_message_decodes_by_its_schema() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cluttered.mcap");
    // `cluttered` has every kind of obstacle.
    let mut config = RunConfig::new(Arena::resolve("cluttered").unwrap(), 1);
    config.record_trace = false;
    record_finished(&path, &config, 0, 50, ControllerKind::Random, 1);
    let rec = Recording::open(&path).unwrap();
    for (topic, schema_name) in topics::ALL {
        assert_eq!(rec.schemas[topic], schema_name);
        // read::messages decodes every message by the schema in the file, or fails.
        let messages = read::messages(&path, topic).unwrap();
        assert!(!messages.is_empty(), "{topic}: no message");
        assert_eq!(messages.len() as u64, rec.counts[topic]);
    }
    let sensors = read::messages(&path, topics::before_step::SENSORS).unwrap();
    for (_, s) in &sensors {
        let readings = s["readings"].as_array().unwrap();
        assert_eq!(readings.len(), 8);
        let max = readings
            .iter()
            .map(|r| r.as_f64().unwrap())
            .fold(0.0, f64::max);
        assert_eq!(s["max"].as_f64().unwrap(), max);
    }
    let arena = &read::messages(&path, topics::ARENA).unwrap()[0].1;
    let entities = arena["entities"].as_array().unwrap();
    assert_eq!(entities.len(), 1 + config.arena.obstacles.len());
    assert_eq!(
        entities[0]["cubes"].as_array().unwrap().len(),
        config.arena.walls.len()
    );
}

#[test]
fn a_torn_file_reads_up_to_its_last_complete_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whole.mcap");
    let config = a4(2);
    let json = describe(&config, 0);
    let options = RecordOptions {
        chunk_size: 4 * 1024,
        flush_every_steps: 0,
        ..RecordOptions::default()
    };
    let mut recorder =
        Recorder::create_with(&path, &info(&config.arena, &config, &json), options).unwrap();
    record_controller(
        &config,
        300,
        ControllerKind::Braitenberg.build(2).as_mut(),
        "braitenberg",
        &mut recorder,
    )
    .unwrap();
    recorder.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let whole = Recording::from_bytes(&bytes).unwrap();
    let mut previous = 0;
    for k in 1..=40 {
        let cut = bytes.len() * k / 41;
        let torn = match Recording::from_bytes(&bytes[..cut]) {
            // A cut before the end of the metadata record holds no run.
            Err(khepera_record::Error::Truncated { before, .. }) if previous == 0 => {
                assert_eq!(before, "its `khepera` metadata record");
                continue;
            }
            other => other.unwrap(),
        };
        assert!(!torn.complete);
        assert!(torn.poses.len() >= previous, "fewer poses at a later cut");
        assert_eq!(torn.poses[..], whole.poses[..torn.poses.len()]);
        previous = torn.poses.len();
    }
    assert!(
        previous > whole.poses.len() / 2,
        "the last cut kept only {previous} poses"
    );
}

/// Every message path in `docs/foxglove-layout.json` names a recorded topic and a field of its
/// schema.
#[test]
fn the_foxglove_layout_names_recorded_fields() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("layout.mcap");
    let config = a4(1);
    record_finished(&path, &config, 0, 5, ControllerKind::Braitenberg, 1);
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    let types: BTreeMap<String, prost_reflect::MessageDescriptor> = summary
        .channels
        .values()
        .map(|c| (c.topic.clone(), read::message_type(c).unwrap()))
        .collect();
    let text = include_str!("../../../docs/foxglove-layout.json");
    let layout: Value = serde_json::from_str(text).unwrap();
    let mut paths = Vec::new();
    fn walk(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::String(s)
                if s.starts_with('/')
                    && !s.starts_with("/move_base")
                    && !s.starts_with("/clicked")
                    && !s.starts_with("/initialpose") =>
            {
                out.push(s.clone())
            }
            Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            Value::Object(o) => {
                for (k, x) in o {
                    if k.starts_with('/') {
                        out.push(k.clone());
                    }
                    walk(x, out);
                }
            }
            _ => {}
        }
    }
    walk(&layout, &mut paths);
    assert!(paths.len() >= 10, "{paths:?}");
    for path in paths {
        let (topic, field) = path.split_once('.').unwrap_or((&path, ""));
        let mut message = types
            .get(topic)
            .unwrap_or_else(|| panic!("{path}: no topic {topic}"))
            .clone();
        let parts: Vec<&str> = field.split('.').filter(|p| !p.is_empty()).collect();
        for (k, part) in parts.iter().enumerate() {
            let name = part.split('[').next().unwrap();
            let f = message
                .get_field_by_name(name)
                .unwrap_or_else(|| panic!("{path}: no field {name}"));
            assert_eq!(part.contains('['), f.is_list(), "{path}: {name} indexed");
            match f.kind() {
                prost_reflect::Kind::Message(m) => message = m,
                _ => assert_eq!(k, parts.len() - 1, "{path}: {name} has no fields"),
            }
        }
    }
}

/// A writer that fails once `limit` bytes are written.
struct Failing {
    written: usize,
    limit: usize,
}

impl std::io::Write for Failing {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.written + buf.len() > self.limit {
            return Err(std::io::Error::other("disk full (test)"));
        }
        self.written += buf.len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for Failing {
    fn seek(&mut self, _: std::io::SeekFrom) -> std::io::Result<u64> {
        Ok(self.written as u64)
    }
}

#[test]
fn a_write_error_on_the_writer_thread_surfaces() {
    let config = a4(1);
    let json = describe(&config, 0);
    let failing = Failing {
        written: 0,
        limit: 256 * 1024,
    };
    let mut recorder = Recorder::new(
        failing,
        &info(&config.arena, &config, &json),
        RecordOptions::default(),
    )
    .unwrap();
    let error = record_controller(
        &config,
        100_000,
        ControllerKind::Braitenberg.build(1).as_mut(),
        "braitenberg",
        &mut recorder,
    )
    .expect_err("the writer fails");
    assert!(error.to_string().contains("disk full (test)"), "{error}");
    // Later calls fail too, and finish reports the failure.
    assert!(recorder.flush().is_err());
    let error = recorder.finish().expect_err("finish after a failure");
    assert!(error.to_string().contains("disk full (test)"), "{error}");
}

#[test]
fn a_dropped_recorder_finishes_its_partial_file_and_the_summary_indexes_it() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("dropped.mcap");
    std::fs::write(&target, b"an earlier recording").unwrap();
    let path = dir.path().join("dropped.mcap.partial");
    let config = a4(4);
    let json = describe(&config, 0);
    {
        let mut recorder = Recorder::create(&target, &info(&config.arena, &config, &json)).unwrap();
        assert_eq!(recorder.partial_path(), Some(path.as_path()));
        record_controller(
            &config,
            333,
            ControllerKind::Braitenberg.build(4).as_mut(),
            "braitenberg",
            &mut recorder,
        )
        .unwrap();
        recorder.flush().unwrap();
        // Flushed: everything so far is in the file, readable while the recorder lives.
        let rec = Recording::open(&path).unwrap();
        assert_eq!(rec.poses.len(), 334);
        assert!(!rec.complete);
    }
    // A recorder dropped without `finish` (a command that failed) leaves the earlier file.
    assert_eq!(std::fs::read(&target).unwrap(), b"an earlier recording");
    let bytes = std::fs::read(&path).unwrap();
    let rec = Recording::from_bytes(&bytes).unwrap();
    assert!(rec.complete && rec.torn.is_none());
    // The summary: statistics, chunk indexes and message indexes as the mcap crate reads them.
    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    let stats = summary.stats.as_ref().unwrap();
    let total: u64 = rec.counts.values().sum();
    assert_eq!(stats.message_count, total);
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    assert_eq!(stats.metadata_count, 1);
    assert_eq!(summary.channels.len(), topics::ALL.len());
    let mut indexed = 0u64;
    for index in &summary.chunk_indexes {
        let offsets = summary.read_message_indexes(&bytes, index).unwrap();
        for (channel, entries) in offsets {
            for entry in entries {
                let message = summary.seek_message(&bytes, index, &entry).unwrap();
                assert_eq!(message.channel.id, channel.id);
                assert_eq!(message.log_time, entry.log_time);
                indexed += 1;
            }
        }
    }
    assert_eq!(indexed, total);
}

#[test]
fn a_finished_recording_replaces_the_earlier_file_and_leaves_no_partial() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    std::fs::write(&path, b"an earlier recording").unwrap();
    let config = a4(5);
    let json = describe(&config, 0);
    let mut recorder = Recorder::create(&path, &info(&config.arena, &config, &json)).unwrap();
    record_controller(
        &config,
        50,
        ControllerKind::Braitenberg.build(5).as_mut(),
        "braitenberg",
        &mut recorder,
    )
    .unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"an earlier recording");
    recorder.finish().unwrap();
    let rec = Recording::open(&path).unwrap();
    assert!(rec.complete);
    assert_eq!(rec.steps(), 50);
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "the partial file stays");
    // A second recorder of the same name while one is under way is refused, not mixed in.
    let first = Recorder::create(&path, &info(&config.arena, &config, &json)).unwrap();
    let second = Recorder::create(&path, &info(&config.arena, &config, &json));
    assert!(
        matches!(
            second,
            Err(khepera_record::Error::File(
                khepera_files::FileError::PartialExists { .. }
            ))
        ),
        "a second recorder of the same name"
    );
    first.finish().unwrap();
}

/// Two recordings of the same seeded run, recorded at the same time on two threads (as
/// `compare` records its cells), are the same bytes: every time in them is robot time, and
/// each recording has its own channels.
#[test]
fn recordings_of_the_same_seed_are_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let record = |name: &str, seed: u64| {
        let path = dir.path().join(name);
        let config = a4(seed);
        record_finished(&path, &config, 0, 200, ControllerKind::Braitenberg, seed);
        std::fs::read(path).unwrap()
    };
    let (a, b, other) = std::thread::scope(|s| {
        let a = s.spawn(|| record("a.mcap", 7));
        let b = s.spawn(|| record("b.mcap", 7));
        let other = s.spawn(|| record("c.mcap", 8));
        (a.join().unwrap(), b.join().unwrap(), other.join().unwrap())
    });
    assert!(a == b, "two recordings of seed 7 differ");
    assert!(a != other, "seeds 7 and 8 make the same file");
    let (a, other) = (
        Recording::from_bytes(&a).unwrap(),
        Recording::from_bytes(&other).unwrap(),
    );
    assert_eq!(a.poses.len(), 201);
    assert_eq!(other.poses.len(), 201);
}

/// Chunks are lz4-compressed by default; zstd and uncompressed chunks hold the same messages
/// and read back the same.
#[test]
fn every_compression_holds_the_same_messages() {
    let dir = tempfile::tempdir().unwrap();
    let config = a4(5);
    let json = describe(&config, 120);
    let record = |name: &str, compression: Option<Compression>| {
        let path = dir.path().join(name);
        let options =
            compression.map_or_else(RecordOptions::default, |compression| RecordOptions {
                compression,
                compression_level: if compression == Compression::Zstd {
                    1
                } else {
                    0
                },
                ..RecordOptions::default()
            });
        let mut recorder =
            Recorder::create_with(&path, &info(&config.arena, &config, &json), options).unwrap();
        let mut controller = ControllerKind::Braitenberg.build(5);
        record_controller(
            &config,
            120,
            controller.as_mut(),
            "braitenberg",
            &mut recorder,
        )
        .unwrap();
        recorder.finish().unwrap();
        path
    };
    let mut steps = Vec::new();
    for (name, compression, label) in [
        ("default.mcap", None, "lz4"),
        ("lz4.mcap", Some(Compression::Lz4), "lz4"),
        ("zstd.mcap", Some(Compression::Zstd), "zstd"),
        ("none.mcap", Some(Compression::None), ""),
    ] {
        let path = record(name, compression);
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
        assert!(summary.chunk_indexes.len() > 1, "{name}");
        for index in &summary.chunk_indexes {
            assert_eq!(index.compression, label, "{name}");
        }
        let rec = Recording::open(&path).unwrap();
        assert!(rec.complete && rec.torn.is_none(), "{name}");
        assert_eq!(rec.poses.len(), 121, "{name}");
        steps.push(read::messages(&path, topics::STEP).unwrap());
    }
    assert_eq!(steps[0].len(), 120);
    assert!(steps.iter().all(|s| *s == steps[0]));
}

/// A recording made before `/step` (`khepera run --arena cluttered --runs 1 --seed 3 --steps
/// 40 --mcap`, a channel per part of a step) reads as it did, and holds what the same run
/// recorded now holds: the poses, the indicators, the learner's states.
#[test]
fn a_recording_made_before_step_reads_as_the_same_run_recorded_now() {
    let old_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("data")
        .join("before-step.mcap");
    let old = Recording::open(&old_path).unwrap();
    assert!(old.complete);
    assert_eq!(old.counts[topics::before_step::SENSORS], 40);
    assert!(!old.counts.contains_key(topics::STEP));
    let description = old.description().unwrap();
    assert_eq!(description.seed, 3);
    assert!(matches!(
        description.command,
        CommandSettings::Run {
            steps: 40,
            runs: 1,
            ..
        }
    ));

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("now.mcap");
    let config = RunConfig::new(Arena::resolve("cluttered").unwrap(), 3);
    record_finished(&path, &config, 40, 40, ControllerKind::Braitenberg, 3);
    let now = Recording::open(&path).unwrap();
    assert_eq!(now.counts[topics::STEP], 40);
    assert_eq!(now.poses, old.poses);
    assert_eq!(now.indicators, old.indicators);
    for (topic, _) in topics::before_step::FIELDS {
        let was: Vec<Value> = read::messages(&old_path, topic)
            .unwrap()
            .into_iter()
            .map(|(_, m)| m)
            .collect();
        let is: Vec<Value> = read::messages(&path, topic)
            .unwrap()
            .into_iter()
            .map(|(_, m)| m)
            .collect();
        assert_eq!(is, was, "{topic}");
    }
}

/// The last step is placed on `/tf` and `/robot/pose` even when it does not fall on the
/// placement rate, and a rate of 1 places every step.
#[test]
fn the_last_step_is_placed_and_a_rate_of_one_places_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let config = a4(4);
    let json = describe(&config, 0);
    for (every, steps, placed) in [
        (5, 23, vec![0, 5, 10, 15, 20, 23]),
        (1, 4, vec![0, 1, 2, 3, 4]),
    ] {
        let path = dir.path().join(format!("every-{every}.mcap"));
        let options = RecordOptions {
            pose_every_steps: every,
            ..RecordOptions::default()
        };
        let mut recorder =
            Recorder::create_with(&path, &info(&config.arena, &config, &json), options).unwrap();
        record_controller(
            &config,
            steps,
            ControllerKind::Braitenberg.build(4).as_mut(),
            "braitenberg",
            &mut recorder,
        )
        .unwrap();
        recorder.finish().unwrap();
        let rec = Recording::open(&path).unwrap();
        assert_eq!(rec.poses.len(), steps as usize + 1);
        for topic in [topics::TF, topics::POSE] {
            let times: Vec<u64> = read::messages(&path, topic)
                .unwrap()
                .iter()
                .map(|(t, _)| t / 200_000_000)
                .collect();
            assert_eq!(times, placed, "{topic} every {every}");
        }
        let last = read::messages(&path, topics::POSE).unwrap();
        let x = last.last().unwrap().1["pose"]["position"]["x"]
            .as_f64()
            .unwrap();
        assert!((x * 1000.0 - f64::from(rec.poses[steps as usize].x)).abs() < 1e-3);
    }
}
