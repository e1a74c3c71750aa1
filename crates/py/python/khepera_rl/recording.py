"""Reading a recording (`khepera run|train|control --mcap FILE.mcap`) into NumPy and pandas.

The file is read with the official MCAP reader and its protobuf decoder (the ``recording``
extra: ``mcap``, ``mcap-protobuf-support``, ``pandas``), linearly, as ``khepera trace`` reads
it: a file whose writer was killed (torn) reads up to its last completed chunk, and
``Recording.complete`` is then ``False`` with ``Recording.missing`` saying what is not there.
A file that ends before its ``khepera`` metadata, or whose records do not parse, is a
:class:`~khepera_rl.errors.RecordingError`.

    >>> rec = read_recording("a4.mcap")          # doctest: +SKIP
    >>> rec.poses[:, 1:3]                        # x, y in mm, one row per pose
    >>> rec.frames["/robot/pose"][["x", "y", "heading"]]
    >>> rec.frames["/indicators"].l_plus.iloc[-1]
"""

from __future__ import annotations

import importlib
import json
import os
import struct
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from khepera_rl.errors import RecordingError

# The scene topics hold nested shapes, not rows: they are counted, not tabulated.
_SCENES = {"/arena", "/robot"}
# The topics whose messages place the robot: their frames have flat x, y (mm) and heading
# (rad) columns instead of Foxglove's nested position (m) and orientation (quaternion).
_POSES = {"/robot/pose", "/tf"}
# 64-bit integers come as strings in protobuf's JSON mapping.
_INTEGERS = ("updates",)
# A `/step` message holds one control step; recordings made before it had a channel per part.
# Its parts are read as rows of those channels' frames, so old and new files read alike.
_STEP = "/step"
_STEP_PARTS = {
    "sensors": "/sensors",
    "command": "/command",
    "reward": "/reward",
    "behaviour": "/behaviour",
    "learner": "/learner",
    "indicators": "/indicators",
}


@dataclass
class Recording:
    """A recording, read.

    - ``metadata``: the ``khepera`` metadata record (``config``, ``arena`` and ``sim`` parsed
      from JSON);
    - ``poses``: the start (on ``/robot/pose``), then one row per step (``/step.pose``; on
      ``/robot/pose`` in recordings made before ``/step``): time (s), x (mm), y (mm),
      heading (rad);
    - ``frames``: one DataFrame per channel but the scenes, a row per message, a ``time_s``
      column (robot time) and the message's fields; a ``/step`` message (one per control
      step, at its end) is a row of each of ``/sensors``, ``/command``, ``/reward``,
      ``/behaviour``, ``/learner`` and ``/indicators``, the channels of the recordings made
      before it, whose files read into the same frames. The fields are flat: ``readings`` as
      eight columns
      ``reading_0``..``reading_7``; ``/robot/pose`` and ``/tf`` as ``x``, ``y`` (mm) and
      ``heading`` (rad) beside their frame ids and ``timestamp``; any other nested field as
      one column per leaf, its path joined with ``_``;
    - ``counts``: messages per topic;
    - ``complete``: whether the file has its summary (a finished recording);
    - ``missing``: for a torn file, what is not there (``None`` for a complete one).
    """

    metadata: dict[str, Any]
    poses: npt.NDArray[np.float64]
    frames: dict[str, Any] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    complete: bool = True
    missing: str | None = None


def _flat(prefix: str, value: Any, out: dict[str, Any]) -> None:
    """``value`` into ``out``, nested dicts as ``prefix_key`` columns and lists as
    ``prefix_k``."""
    if isinstance(value, dict):
        for k, v in value.items():
            _flat(f"{prefix}_{k}" if prefix else str(k), v, out)
    elif isinstance(value, list):
        for k, v in enumerate(value):
            _flat(f"{prefix}_{k}", v, out)
    else:
        out[prefix] = value


def _heading(q: Any) -> float:
    """The heading of a rotation about z (the recorder's quaternions are such rotations)."""
    return 2.0 * float(np.arctan2(q.z, q.w))


def _row(topic: str, message: Any, to_dict: Any) -> dict[str, Any]:
    if topic in _POSES:
        place = message.pose if topic == "/robot/pose" else message
        p = place.position if topic == "/robot/pose" else place.translation
        q = place.orientation if topic == "/robot/pose" else place.rotation
        nested: dict[str, Any] = to_dict(
            message, preserving_proto_field_name=True, always_print_fields_with_no_presence=True
        )
        nested.pop("pose", None)
        nested.pop("translation", None)
        nested.pop("rotation", None)
        row: dict[str, Any] = {}
        _flat("", nested, row)
        row.update(x=p.x * 1000.0, y=p.y * 1000.0, heading=_heading(q))
        return row
    nested = to_dict(
        message, preserving_proto_field_name=True, always_print_fields_with_no_presence=True
    )
    if topic == "/sensors":
        for k, r in enumerate(nested.pop("readings", [])):
            nested[f"reading_{k}"] = r
    row = {}
    _flat("", nested, row)
    for key in _INTEGERS:
        if key in row:
            row[key] = int(row[key])
    return row


def _poses(
    placed: list[tuple[float, float, float, float]],
    stepped: list[tuple[float, float, float, float]],
) -> list[tuple[float, float, float, float]]:
    """The start (the first pose on /robot/pose), then every step's pose from /step; or, for a
    recording made before /step, every pose on /robot/pose."""
    if placed and stepped:
        return placed[:1] + stepped
    return placed


def _torn(error: BaseException) -> bool:
    """Whether ``error``, raised while reading records, is the end of a torn file: the mcap
    reader raises ``EndOfFile`` where a record header is cut and ``struct.error`` where a
    record's fields are."""
    end_of_file = importlib.import_module("mcap.exceptions").EndOfFile
    return isinstance(error, (end_of_file, struct.error, EOFError))


def read_recording(path: str | os.PathLike[str]) -> Recording:
    """Reads the recording at ``path`` (see :class:`Recording`). The readers are optional
    dependencies (the ``recording`` extra), imported here.

    Raises:
        RecordingError: the file ends before its ``khepera`` metadata record, or a record
            does not parse or fails its checksum before the file's end.
        FileNotFoundError, OSError: the file cannot be opened.
    """
    pd = importlib.import_module("pandas")
    to_dict = importlib.import_module("google.protobuf.json_format").MessageToDict
    mcap_errors = importlib.import_module("mcap.exceptions")
    reader_class = importlib.import_module("mcap.reader").NonSeekingReader
    decoder_factory = importlib.import_module("mcap_protobuf.decoder").DecoderFactory
    name = os.fspath(path)
    metadata: dict[str, Any] = {}
    # The poses on /robot/pose, and those of /step (every step's, where /robot/pose has the
    # start and then one every few steps; recordings before /step have them all on
    # /robot/pose).
    placed: list[tuple[float, float, float, float]] = []
    stepped: list[tuple[float, float, float, float]] = []
    rows: dict[str, list[dict[str, Any]]] = {}
    counts: dict[str, int] = {}
    missing: str | None = None
    decoders = decoder_factory()
    with open(name, "rb") as f:
        reader = reader_class(f, validate_crcs=True, decoder_factories=[decoders])
        try:
            # Written before the first message: the rest of the file is read once, below.
            for m in reader.iter_metadata():
                if m.name == "khepera":
                    metadata = dict(m.metadata)
                    break
        except Exception as e:
            if not _torn(e):
                raise RecordingError(f"{name}: damaged before its `khepera` metadata: {e}") from e
        if not metadata:
            raise RecordingError(
                f"{name}: truncated: the file ends before its `khepera` metadata record "
                f"({os.path.getsize(name)} bytes), so it holds no run"
            )
    read = 0
    with open(name, "rb") as f:
        reader = reader_class(f, validate_crcs=True, decoder_factories=[decoders])
        try:
            for _, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
                topic = channel.topic
                counts[topic] = counts.get(topic, 0) + 1
                read += 1
                t = message.log_time / 1e9
                if topic == "/robot/pose":
                    p, q = decoded.pose.position, decoded.pose.orientation
                    placed.append((t, p.x * 1000.0, p.y * 1000.0, _heading(q)))
                if topic == _STEP:
                    if decoded.HasField("pose"):
                        s = decoded.pose
                        stepped.append((t, s.x_mm, s.y_mm, s.heading))
                    for part, legacy in _STEP_PARTS.items():
                        row = _row(legacy, getattr(decoded, part), to_dict)
                        row["time_s"] = t
                        rows.setdefault(legacy, []).append(row)
                elif topic not in _SCENES:
                    row = _row(topic, decoded, to_dict)
                    row["time_s"] = t
                    rows.setdefault(topic, []).append(row)
        except Exception as e:
            if isinstance(e, mcap_errors.McapError) and not _torn(e):
                raise RecordingError(
                    f"{name}: damaged after {read} messages: {type(e).__name__}: {e}"
                ) from e
            if not _torn(e):
                raise
            steps = counts.get(_STEP, 0) + counts.get("/indicators", 0)
            missing = (
                f"the file is torn (its writer was killed): it ends inside a record after "
                f"{read} messages, so the end of the run after its last complete chunk, the "
                f"summary and the footer are missing; {steps} steps and "
                f"{len(_poses(placed, stepped))} poses were read"
            )
    for key in ("config", "arena", "sim"):
        if key in metadata:
            metadata[key] = json.loads(metadata[key])
    frames = {topic: pd.DataFrame(r) for topic, r in rows.items()}
    return Recording(
        metadata=metadata,
        poses=np.array(_poses(placed, stepped), dtype=np.float64).reshape(-1, 4),
        frames=frames,
        counts=counts,
        complete=missing is None,
        missing=missing,
    )
