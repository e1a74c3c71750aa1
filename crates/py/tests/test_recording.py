"""khepera_rl.recording reads what `khepera trace` reads: a finished recording, and a torn one
(its writer killed mid-run) up to its last complete chunk, saying what is missing; its frames
are flat columns."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import khepera_rl as k
from khepera_rl.recording import read_recording

from cli import khepera

STEPS = 1500
TORN = 20


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("recording") / "run.mcap"
    khepera("run", "--arena", "cluttered", "--runs", "1", "--seed", "3", "--steps", str(STEPS),
            "--mcap", str(path))
    return path


def traced(path: Path, svg: Path) -> int | None:
    """The poses `khepera trace` reads from ``path``, or None when it refuses the file."""
    out = khepera("trace", str(path), "--svg", str(svg), check=False)
    if out.returncode != 0:
        return None
    found = re.search(r"trace of (\d+) poses", out.stderr)
    assert found, out.stderr
    return int(found.group(1))


def test_a_finished_recording_reads_whole(recording: Path) -> None:
    rec = read_recording(recording)
    assert rec.complete and rec.missing is None
    assert rec.poses.shape == (STEPS + 1, 4)
    assert traced(recording, recording.with_suffix(".svg")) == STEPS + 1


def test_torn_recordings_read_what_trace_reads(recording: Path, tmp_path: Path) -> None:
    data = recording.read_bytes()
    # Cut anywhere: in the header and metadata, in chunks, message indexes, the summary.
    offsets = np.linspace(8, len(data) - 1, TORN).astype(int)
    read = refused = 0
    for offset in offsets:
        torn = tmp_path / f"torn-{offset}.mcap"
        torn.write_bytes(data[:offset])
        poses = traced(torn, tmp_path / f"torn-{offset}.svg")
        if poses is None:
            # trace refuses a file cut before its metadata, or holding no pose: the reader
            # raises for the first and reads no pose from the second.
            try:
                rec = read_recording(torn)
            except k.RecordingError as e:
                assert "metadata" in str(e), e
            else:
                assert len(rec.poses) == 0 and not rec.complete
            refused += 1
            continue
        rec = read_recording(torn)
        assert len(rec.poses) == poses, offset
        assert not rec.complete, offset
        assert rec.missing is not None and "summary" in rec.missing, offset
        assert f"{poses} poses" in rec.missing, offset
        # The start and a placement every 5 steps on /robot/pose; every step's pose on /step.
        assert rec.counts.get("/robot/pose", 0) <= poses
        assert rec.counts.get("/step", 0) == poses - 1
        read += 1
    assert read >= TORN // 2 and refused >= 1, (read, refused)


def test_frames_are_flat_columns(recording: Path) -> None:
    rec = read_recording(recording)
    pose = rec.frames["/robot/pose"]
    assert {"x", "y", "heading", "time_s", "frame_id"} <= set(pose.columns)
    # /robot/pose places the robot every 5 steps (0.2 s each): those rows of the poses.
    placed = pose[["time_s", "x", "y", "heading"]].to_numpy()
    rows = np.rint(placed[:, 0] / 0.2).astype(int)
    assert list(rows) == list(range(0, STEPS + 1, 5))
    assert np.allclose(placed, rec.poses[rows], rtol=0, atol=1e-3)
    tf = rec.frames["/tf"]
    assert {"x", "y", "heading", "parent_frame_id", "child_frame_id"} <= set(tf.columns)
    assert np.allclose(tf[["x", "y"]].to_numpy(), pose[["x", "y"]].to_numpy())
    for topic, frame in rec.frames.items():
        for column in frame.columns:
            assert not isinstance(frame[column].iloc[0], (dict, list)), (topic, column)


def test_a_recording_path_may_be_a_path_object(recording: Path) -> None:
    assert read_recording(Path(recording)).complete
