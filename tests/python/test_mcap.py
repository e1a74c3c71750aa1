"""Guards the MCAP files of `khepera run --mcap` against the official Python reader (`mcap`,
CRCs validated, with its protobuf decoder `mcap-protobuf-support`): every channel, its schema,
message counts and decoded values of every channel; and khepera_rl.recording, which reads a
recording into NumPy and pandas.

The binary is $KHEPERA_BIN, or target/debug/khepera (built by `cargo test`).
"""

import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from google.protobuf.json_format import MessageToDict
from mcap.exceptions import EndOfFile
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory

ROOT = pathlib.Path(__file__).resolve().parents[2]
KHEPERA = os.environ.get("KHEPERA_BIN", str(ROOT / "target" / "debug" / "khepera"))
STEPS = 500

CHANNELS = {
    "/arena": "foxglove.SceneUpdate",
    "/robot": "foxglove.SceneUpdate",
    "/tf": "foxglove.FrameTransform",
    "/robot/pose": "foxglove.PoseInFrame",
    "/step": "step.Step",
}
# A recording made before /step, with a channel per part of a step (`khepera run --arena
# cluttered --runs 1 --seed 3 --steps 40 --mcap`).
BEFORE_STEP = ROOT / "crates" / "record" / "tests" / "data" / "before-step.mcap"
PARTS = ["sensors", "command", "reward", "behaviour", "learner", "indicators"]


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    if not os.path.exists(KHEPERA):
        pytest.fail(f"no khepera binary at {KHEPERA}: run `cargo build -p cli` or set KHEPERA_BIN")
    path = tmp_path_factory.mktemp("mcap") / "run.mcap"
    out = subprocess.run(
        [KHEPERA, "run", "--arena", "cluttered", "--runs", "2", "--seed", "3", "--steps", str(STEPS),
         "--json", "--mcap", str(path)],
        check=True, capture_output=True, text=True,
    )
    return path, json.loads(out.stdout)


def read_all(path):
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        metadata = list(reader.iter_metadata())
        messages = [
            (channel.topic, schema, message, decoded)
            for schema, channel, message, decoded in reader.iter_decoded_messages()
        ]
    return summary, metadata, messages


def as_dict(decoded):
    return MessageToDict(decoded, preserving_proto_field_name=True, always_print_fields_with_no_presence=True)


def test_channels_schemas_and_counts(recording):
    path, _ = recording
    summary, _, messages = read_all(path)
    assert summary is not None and summary.statistics is not None
    topics = {c.topic: c for c in summary.channels.values()}
    assert set(topics) == set(CHANNELS)
    for topic, channel in topics.items():
        assert channel.message_encoding == "protobuf"
        schema = summary.schemas[channel.schema_id]
        assert schema.name == CHANNELS[topic]
        assert schema.encoding == "protobuf"
    counts = {}
    for topic, _, _, _ in messages:
        counts[topic] = counts.get(topic, 0) + 1
    assert counts["/arena"] == 1
    # The robot placed at the start and once a robot second (every 5th step; 500 is a multiple).
    assert counts["/tf"] == counts["/robot/pose"] == 1 + STEPS // 5
    assert counts["/step"] == STEPS
    assert 2 <= counts["/robot"] <= STEPS + 2
    assert summary.statistics.message_count == len(messages)
    assert len(summary.chunk_indexes) > 1


def test_metadata(recording):
    path, _ = recording
    _, metadata, _ = read_all(path)
    [khepera] = [m for m in metadata if m.name == "khepera"]
    assert khepera.metadata["seed"] == "3"
    assert khepera.metadata["command"] == "run"
    assert khepera.metadata["version"]
    config = json.loads(khepera.metadata["config"])
    assert config["steps"] == STEPS and config["controller"] == "braitenberg"
    assert config["sim"]["sensor"]["range_mm"] > 0
    arena = json.loads(khepera.metadata["arena"])
    assert arena["name"] == "cluttered"


def test_decoded_values(recording):
    path, run = recording
    _, _, messages = read_all(path)
    by_topic = {}
    for topic, _, message, decoded in messages:
        by_topic.setdefault(topic, []).append((message.log_time, decoded))
    assert set(by_topic) == set(CHANNELS)
    # One /step a control step, at its end; its parts as the channels they were.
    assert [t for t, _ in by_topic["/step"]] == [k * 200_000_000 for k in range(1, STEPS + 1)]
    for part in PARTS:
        by_topic[f"/{part}"] = [(t, getattr(s, part)) for t, s in by_topic["/step"]]

    # Robot time: 0.2 s per control step.
    poses = by_topic["/robot/pose"]
    assert [t for t, _ in poses] == [k * 200_000_000 for k in range(0, STEPS + 1, 5)]
    last_time, last_pose = poses[-1]
    assert (last_pose.timestamp.seconds, last_pose.timestamp.nanos) == (STEPS // 5, 0)
    assert last_pose.frame_id == "arena"
    # Metres: the robot stays inside an arena well under 2 m wide.
    p = last_pose.pose.position
    assert abs(p.x) < 2 and abs(p.y) < 2 and p.z == 0
    q = last_pose.pose.orientation
    assert math.isclose(q.x**2 + q.y**2 + q.z**2 + q.w**2, 1, rel_tol=1e-9)
    tf = by_topic["/tf"][-1][1]
    assert tf.parent_frame_id == "arena" and tf.child_frame_id == "robot"
    assert (tf.translation.x, tf.translation.y, tf.translation.z) == (p.x, p.y, p.z)
    # /step holds every step's pose, in mm; the placements are those of their steps.
    steps = by_topic["/step"]
    assert all(s.HasField("pose") for _, s in steps)
    last_step = steps[-1][1].pose
    assert math.isclose(last_step.x_mm, p.x * 1000, rel_tol=1e-6, abs_tol=1e-6)
    assert math.isclose(last_step.y_mm, p.y * 1000, rel_tol=1e-6, abs_tol=1e-6)

    arena = by_topic["/arena"][0][1]
    ids = [e.id for e in arena.entities]
    assert ids[0] == "walls" and all(i.startswith("obstacle-") for i in ids[1:])
    assert any(e.cylinders for e in arena.entities) and any(e.cubes for e in arena.entities)
    robot = by_topic["/robot"][0][1].entities[0]
    assert robot.id == "robot" and robot.frame_id == "robot" and robot.frame_locked
    assert len(robot.lines[0].points) == 16 and robot.lines[0].type == 2
    # Then the eight rays, unlit, one entity each; later updates replace the rays that changed.
    rays = by_topic["/robot"][1][1].entities
    assert [e.id for e in rays] == [f"ray-{k}" for k in range(8)]
    assert all(e.frame_locked and len(e.lines[0].points) == 0 for e in rays)
    for _, update in by_topic["/robot"][2:]:
        for e in update.entities:
            line = e.lines[0]
            assert e.id in {f"ray-{k}" for k in range(8)} and line.type == 2
            assert len(line.points) in (0, 2)

    for _, s in by_topic["/sensors"]:
        assert len(s.readings) == 8 and all(0 <= r <= 1 for r in s.readings)
        # 10-bit readings k / 1023 as 32-bit floats: k is recovered exactly.
        assert all(abs(r * 1023 - round(r * 1023)) < 1e-3 for r in s.readings)
        assert s.max == max(s.readings)
    behaviours = [b for _, b in by_topic["/behaviour"]]
    assert {b.avoidance for b in behaviours} <= {0, 1}
    for (_, s), b in zip(by_topic["/sensors"], behaviours):
        assert s.detected == (b.avoidance == 1)
    for (_, r), b in zip(by_topic["/reward"], behaviours):
        assert r.value in (-1, 0, 1) and r.counted == (b.avoidance == 1)
    for (_, c), b in zip(by_topic["/command"], behaviours):
        if b.avoidance == 0:  # the forward behaviour's command, 10 units per wheel
            assert (c.left, c.right) == (10, 10)
        else:
            assert -127 <= c.left <= 127 and -127 <= c.right <= 127
    learner = as_dict(by_topic["/learner"][-1][1])
    assert learner["name"] == "braitenberg" and learner["phase"] == "run"
    assert "q_value" not in learner  # a fixed controller has no Q value: the field is absent

    # The final indicators are those of the run (the first seed's), as `--json` prints them.
    last = by_topic["/indicators"][-1][1]
    first = run["runs"][0]
    assert first["seed"] == 3
    for key in ["l_plus", "l_minus", "g", "distance_mm"]:
        assert math.isclose(getattr(last, key), first[key], rel_tol=1e-6, abs_tol=1e-6), key
    for key in ["avoidance_moves", "steps", "encounters"]:
        assert getattr(last, key) == first[key], key


def test_khepera_rl_reads_a_recording_into_numpy_and_pandas(recording):
    # The module of the source tree (its file); its errors are the installed package's.
    import importlib.util

    source = ROOT / "crates" / "py" / "python" / "khepera_rl" / "recording.py"
    spec = importlib.util.spec_from_file_location("khepera_recording", source)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    path, run = recording
    rec = module.read_recording(path)
    assert rec.complete
    assert rec.metadata["seed"] == "3" and rec.metadata["arena"]["name"] == "cluttered"
    assert rec.poses.shape == (STEPS + 1, 4)
    assert rec.poses[-1, 0] == STEPS / 5
    first = run["runs"][0]
    indicators = rec.frames["/indicators"]
    assert len(indicators) == STEPS
    assert math.isclose(indicators["l_plus"].iloc[-1], first["l_plus"], rel_tol=1e-6)
    assert indicators["avoidance_moves"].iloc[-1] == first["avoidance_moves"]
    sensors = rec.frames["/sensors"]
    assert [f"reading_{k}" for k in range(8)] == [c for c in sensors.columns if c.startswith("reading_")]
    assert (sensors[[f"reading_{k}" for k in range(8)]].max(axis=1) == sensors["max"]).all()
    assert set(rec.counts) == set(CHANNELS)
    assert rec.frames["/learner"]["name"].iloc[-1] == "braitenberg"


def test_a_file_without_summary_reads_linearly(recording, tmp_path):
    path, _ = recording
    data = path.read_bytes()
    # Torn in the middle of the chunk that spans the file's middle, as a kill during a chunk's
    # write leaves it (a fixed byte count would land anywhere, e.g. inside a message index).
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunk = max(
        (c for c in summary.chunk_indexes if c.chunk_start_offset < len(data) // 2),
        key=lambda c: c.chunk_start_offset,
    )
    torn = tmp_path / "torn.mcap"
    torn.write_bytes(data[: chunk.chunk_start_offset + chunk.chunk_length // 2])
    read = 0
    with open(torn, "rb") as f:
        with pytest.raises(EndOfFile):  # the torn end, after every completed chunk
            for _ in NonSeekingReader(f, validate_crcs=True).iter_messages(log_time_order=False):
                read += 1
    # Cut in the chunk spanning the middle: the messages of every chunk before it read.
    assert read > summary.statistics.message_count // 3, (read, summary.statistics.message_count)


def test_a_recording_made_before_step_reads_into_the_same_frames(tmp_path):
    import importlib.util

    source = ROOT / "crates" / "py" / "python" / "khepera_rl" / "recording.py"
    spec = importlib.util.spec_from_file_location("khepera_recording_old", source)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    old = module.read_recording(BEFORE_STEP)
    assert old.complete and "/step" not in old.counts and old.counts["/sensors"] == 40
    path = tmp_path / "now.mcap"
    subprocess.run(
        [KHEPERA, "run", "--arena", "cluttered", "--runs", "1", "--seed", "3", "--steps", "40",
         "--mcap", str(path)],
        check=True, capture_output=True, text=True,
    )
    now = module.read_recording(path)
    assert now.counts["/step"] == 40
    assert np.allclose(now.poses, old.poses, rtol=0, atol=1e-3)
    for part in PARTS:
        was, is_ = old.frames[f"/{part}"], now.frames[f"/{part}"]
        assert list(is_.columns) == list(was.columns), part
        # The parts all stand at the step's end now; they were at its start for some.
        values = [c for c in was.columns if c != "time_s"]
        assert is_[values].equals(was[values]), part
