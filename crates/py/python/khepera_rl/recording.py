"""Reading a recording (`khepera run|train|control --mcap FILE.mcap`) into NumPy and pandas.

The file is read with the official MCAP reader and its protobuf decoder (the ``recording``
extra: ``mcap``, ``mcap-protobuf-support``, ``pandas``). A file whose writer was killed reads up
to its last completed chunk (``Recording.complete`` is then ``False``).

    >>> rec = read_recording("a4.mcap")          # doctest: +SKIP
    >>> rec.poses[:, 1:3]                        # x, y in mm, one row per pose
    >>> rec.frames["/indicators"].l_plus.iloc[-1]
"""

from __future__ import annotations

import importlib
import json
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

# The scene topics hold nested shapes, not rows: they are counted, not tabulated.
_SCENES = {"/arena", "/robot"}


@dataclass
class Recording:
    """A recording, read.

    - ``metadata``: the ``khepera`` metadata record (``config`` and ``arena`` parsed from JSON);
    - ``poses``: one row per ``/robot/pose`` message: time (s), x (mm), y (mm), heading (rad);
    - ``frames``: one DataFrame per channel but the scenes, a row per message, a ``time_s``
      column (robot time) and the message's fields (``readings`` as eight columns
      ``reading_0``..``reading_7``);
    - ``counts``: messages per topic; ``complete``: whether the file has its summary.
    """

    metadata: dict[str, Any]
    poses: npt.NDArray[np.float64]
    frames: dict[str, Any] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    complete: bool = True


def _row(topic: str, message: Any, to_dict: Any) -> dict[str, Any]:
    row: dict[str, Any] = to_dict(
        message, preserving_proto_field_name=True, always_print_fields_with_no_presence=True
    )
    if topic == "/sensors":
        for k, r in enumerate(row.pop("readings", [])):
            row[f"reading_{k}"] = r
    for key in ("updates",):  # 64-bit integers come as strings in protobuf's JSON mapping
        if key in row:
            row[key] = int(row[key])
    return row


def read_recording(path: str | os.PathLike[str]) -> Recording:
    """Reads the recording at ``path`` (see :class:`Recording`). The readers are optional
    dependencies (the ``recording`` extra), imported here."""
    pd = importlib.import_module("pandas")
    to_dict = importlib.import_module("google.protobuf.json_format").MessageToDict
    end_of_file = importlib.import_module("mcap.exceptions").EndOfFile
    reader_class = importlib.import_module("mcap.reader").NonSeekingReader
    decoder_factory = importlib.import_module("mcap_protobuf.decoder").DecoderFactory
    metadata: dict[str, Any] = {}
    poses: list[tuple[float, float, float, float]] = []
    rows: dict[str, list[dict[str, Any]]] = {}
    counts: dict[str, int] = {}
    complete = True
    decoders = decoder_factory()
    with open(path, "rb") as f:
        reader = reader_class(f, validate_crcs=True, decoder_factories=[decoders])
        try:
            # Written before the first message: the rest of the file is read once, below.
            for m in reader.iter_metadata():
                if m.name == "khepera":
                    metadata = dict(m.metadata)
                    break
        except end_of_file:
            complete = False
    with open(path, "rb") as f:
        reader = reader_class(f, validate_crcs=True, decoder_factories=[decoders])
        try:
            for _, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
                topic = channel.topic
                counts[topic] = counts.get(topic, 0) + 1
                t = message.log_time / 1e9
                if topic == "/robot/pose":
                    p, q = decoded.pose.position, decoded.pose.orientation
                    heading = 2.0 * float(np.arctan2(q.z, q.w))
                    poses.append((t, p.x * 1000.0, p.y * 1000.0, heading))
                if topic not in _SCENES:
                    row = _row(topic, decoded, to_dict)
                    row["time_s"] = t
                    rows.setdefault(topic, []).append(row)
        except end_of_file:
            complete = False
    for key in ("config", "arena", "sim"):
        if key in metadata:
            metadata[key] = json.loads(metadata[key])
    frames = {topic: pd.DataFrame(r) for topic, r in rows.items()}
    return Recording(
        metadata=metadata,
        poses=np.array(poses, dtype=np.float64).reshape(-1, 4),
        frames=frames,
        counts=counts,
        complete=complete,
    )
