#!/usr/bin/env python3
"""Writes the JSON Schemas of crates/record/schemas/ (run from anywhere; no dependencies).

The foxglove.* schemas follow Foxglove's published JSON Schemas field for field (names, types,
enums, required fields), with every nested type written inline as Foxglove's generated schemas
do (no $ref: the app reads the schema to offer message paths). The khepera.* schemas describe
this project's own JSON channels. `cargo test -p khepera-record` checks the files are current.
"""

import json
import pathlib

HERE = pathlib.Path(__file__).resolve().parent


def time(description):
    return {
        "type": "object",
        "title": "time",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999},
        },
        "description": description,
    }


def duration(description):
    return {
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": {"type": "integer"},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999},
        },
        "description": description,
    }


def obj(title, description, properties, required=None):
    schema = {"title": title, "description": description, "type": "object", "properties": properties}
    schema["required"] = list(properties) if required is None else required
    return schema


def num(description):
    return {"type": "number", "description": description}


def vector3(description):
    return obj("foxglove.Vector3", description, {k: num(f"{k} coordinate length") for k in "xyz"})


def point3(description):
    return obj("foxglove.Point3", description, {k: num(f"{k} coordinate position") for k in "xyz"})


def quaternion(description):
    return obj("foxglove.Quaternion", description, {k: num(f"{k} value") for k in "xyzw"})


def pose(description):
    return obj(
        "foxglove.Pose",
        description,
        {
            "position": vector3("Point denoting position in 3D space"),
            "orientation": quaternion("Quaternion denoting orientation in 3D space"),
        },
    )


def color(description):
    names = {"r": "Red", "g": "Green", "b": "Blue", "a": "Alpha"}
    return obj("foxglove.Color", description, {k: num(f"{v} value between 0 and 1") for k, v in names.items()})


def array(items, description):
    return {"type": "array", "items": items, "description": description}


def enum(title, description, values):
    return {
        "title": title,
        "description": description,
        "oneOf": [{"title": name, "const": i, "description": d} for i, (name, d) in enumerate(values)],
    }


def scene_update():
    arrow = obj(
        "foxglove.ArrowPrimitive",
        "A primitive representing an arrow",
        {
            "pose": pose("Position of the arrow's tail and orientation of the arrow. Identity orientation means the arrow points in the +x direction."),
            "shaft_length": num("Length of the arrow shaft"),
            "shaft_diameter": num("Diameter of the arrow shaft"),
            "head_length": num("Length of the arrow head"),
            "head_diameter": num("Diameter of the arrow head"),
            "color": color("Color of the arrow"),
        },
    )
    cube = obj(
        "foxglove.CubePrimitive",
        "A primitive representing a cube or rectangular prism",
        {
            "pose": pose("Position of the center of the cube and orientation of the cube"),
            "size": vector3("Size of the cube along each axis"),
            "color": color("Color of the cube"),
        },
    )
    sphere = obj(
        "foxglove.SpherePrimitive",
        "A primitive representing a sphere or ellipsoid",
        {
            "pose": pose("Position of the center of the sphere and orientation of the sphere"),
            "size": vector3("Size (diameter) of the sphere along each axis"),
            "color": color("Color of the sphere"),
        },
    )
    cylinder = obj(
        "foxglove.CylinderPrimitive",
        "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
        {
            "pose": pose("Position of the center of the cylinder and orientation of the cylinder. The flat face(s) are perpendicular to the z-axis."),
            "size": vector3("Size of the cylinder's bounding box"),
            "bottom_scale": num("0-1, ratio of the diameter of the cylinder's bottom face (min z) to the bottom of the bounding box"),
            "top_scale": num("0-1, ratio of the diameter of the cylinder's top face (max z) to the top of the bounding box"),
            "color": color("Color of the cylinder"),
        },
    )
    line = obj(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        {
            "type": enum(
                "foxglove.LineType",
                "Drawing primitive to use for lines",
                [
                    ("LINE_STRIP", "Connected line segments: 0-1, 1-2, ..., (n-1)-n"),
                    ("LINE_LOOP", "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0"),
                    ("LINE_LIST", "Individual line segments: 0-1, 2-3, 4-5, ..."),
                ],
            ),
            "pose": pose("Origin of lines relative to reference frame"),
            "thickness": num("Line thickness"),
            "scale_invariant": {
                "type": "boolean",
                "description": "Indicates whether `thickness` is a fixed size in screen pixels (true), or specified in world coordinates and scales with distance from the camera (false)",
            },
            "points": array(point3("A point representing a position in 3D space"), "Points along the line"),
            "color": color("Solid color to use for the whole line. Ignored if `colors` is non-empty."),
            "colors": array(color("A color in RGBA format"), "Per-point colors (if specified, must have the same length as `points`)."),
            "indices": array({"type": "integer", "minimum": 0}, "Indices into the `points` and `colors` attribute arrays, which can be used to avoid duplicating attribute data.\n\nIf omitted or empty, indexing will not be used. This default behavior is equivalent to specifying [0, 1, ..., N-1] for the indices (where N is the number of `points` provided)."),
        },
    )
    triangle = obj(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles or a surface tiled by triangles",
        {
            "pose": pose("Origin of triangles relative to reference frame"),
            "points": array(point3("A point representing a position in 3D space"), "Vertices to use for triangles, interpreted as a list of triples (0-1-2, 3-4-5, ...)"),
            "color": color("Solid color to use for the whole shape. Ignored if `colors` is non-empty."),
            "colors": array(color("A color in RGBA format"), "Per-vertex colors (if specified, must have the same length as `points`)."),
            "indices": array({"type": "integer", "minimum": 0}, "Indices into the `points` and `colors` attribute arrays, which can be used to avoid duplicating attribute data.\n\nIf omitted or empty, indexing will not be used. This default behavior is equivalent to specifying [0, 1, ..., N-1] for the indices (where N is the number of `points` provided)."),
        },
    )
    text = obj(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        {
            "pose": pose("Position of the center of the text box and orientation of the text. Identity orientation means the text is oriented in the xy-plane and flows from -x to +x."),
            "billboard": {"type": "boolean", "description": "Whether the text should respect `pose.orientation` (false) or always face the camera (true)"},
            "font_size": num("Font size (height of one line of text)"),
            "scale_invariant": {"type": "boolean", "description": "Indicates whether `font_size` is a fixed size in screen pixels (true), or specified in world coordinates and scales with distance from the camera (false)"},
            "color": color("Color of the text"),
            "text": {"type": "string", "description": "Text"},
        },
    )
    model = obj(
        "foxglove.ModelPrimitive",
        "A primitive representing a 3D model file loaded from an external URL or embedded data",
        {
            "pose": pose("Origin of model relative to reference frame"),
            "scale": vector3("Scale factor to apply to the model along each axis"),
            "color": color("Solid color to use for the whole model if `override_color` is true."),
            "override_color": {"type": "boolean", "description": "Whether to use the color specified in `color` instead of any materials embedded in the original model."},
            "url": {"type": "string", "description": "URL pointing to model file. One of `url` or `data` should be provided."},
            "media_type": {"type": "string", "description": "[Media type](https://developer.mozilla.org/en-US/docs/Web/HTTP/Basics_of_HTTP/MIME_types) of embedded model (e.g. `model/gltf-binary`). Required if `data` is provided instead of `url`. Overrides the inferred media type if `url` is provided."},
            "data": {"type": "string", "contentEncoding": "base64", "description": "Embedded model. One of `url` or `data` should be provided. If `data` is provided, `media_type` must be set to indicate the type of the data."},
        },
    )
    key_value = obj(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        {"key": {"type": "string", "description": "Key"}, "value": {"type": "string", "description": "Value"}},
    )
    entity = obj(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene. An entity may be composed of multiple primitives which all share the same frame of reference.",
        {
            "timestamp": time("Timestamp of the entity"),
            "frame_id": {"type": "string", "description": "Frame of reference"},
            "id": {"type": "string", "description": "Identifier for the entity. A entity will replace any prior entity on the same topic with the same `id`."},
            "lifetime": duration("Length of time (relative to `timestamp`) after which the entity should be automatically removed. Zero value indicates the entity should remain visible until it is replaced or deleted."),
            "frame_locked": {"type": "boolean", "description": "Whether the entity should keep its location in the fixed frame (false) or follow the frame specified in `frame_id` as it moves relative to the fixed frame (true)"},
            "metadata": array(key_value, "Additional user-provided metadata associated with the entity. Keys must be unique."),
            "arrows": array(arrow, "Arrow primitives"),
            "cubes": array(cube, "Cube primitives"),
            "spheres": array(sphere, "Sphere primitives"),
            "cylinders": array(cylinder, "Cylinder primitives"),
            "lines": array(line, "Line primitives"),
            "triangles": array(triangle, "Triangle list primitives"),
            "texts": array(text, "Text primitives"),
            "models": array(model, "Model primitives"),
        },
    )
    deletion = obj(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        {
            "timestamp": time("Timestamp of the deletion. Only matching entities earlier than this timestamp will be deleted."),
            "type": enum(
                "foxglove.SceneEntityDeletionType",
                "Type of deletion action to perform",
                [
                    ("MATCHING_ID", "Delete the existing entity on the same topic that has the provided `id`"),
                    ("ALL", "Delete all existing entities on the same topic"),
                ],
            ),
            "id": {"type": "string", "description": "Identifier which must match if `type` is `MATCHING_ID`."},
        },
    )
    return obj(
        "foxglove.SceneUpdate",
        "An update to the entities displayed in a 3D scene",
        {"deletions": array(deletion, "Scene entities to delete"), "entities": array(entity, "Scene entities to add or replace")},
    )


def frame_transform():
    return obj(
        "foxglove.FrameTransform",
        "A transform between two reference frames in 3D space",
        {
            "timestamp": time("Timestamp of transform"),
            "parent_frame_id": {"type": "string", "description": "Name of the parent frame"},
            "child_frame_id": {"type": "string", "description": "Name of the child frame"},
            "translation": vector3("Translation component of the transform"),
            "rotation": quaternion("Rotation component of the transform"),
        },
    )


def pose_in_frame():
    return obj(
        "foxglove.PoseInFrame",
        "A timestamped pose for an object or reference frame in 3D space",
        {
            "timestamp": time("Timestamp of pose"),
            "frame_id": {"type": "string", "description": "Frame of reference for pose position and orientation"},
            "pose": pose("Pose in 3D space"),
        },
    )


def integer(description, minimum=None):
    schema = {"type": "integer", "description": description}
    if minimum is not None:
        schema["minimum"] = minimum
    return schema


def khepera():
    sensors = obj(
        "khepera.Sensors",
        "The eight infra-red proximity readings a control step acted on, in [0, 1] (index = paper number - 1: 0-5 front left to right, 6 back right, 7 back left)",
        {
            "readings": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1}, "minItems": 8, "maxItems": 8, "description": "Readings of sensors 1..8, rounded to the fewest decimals that still tell the quantisation levels k / levels apart (4 decimals for the robot's 10-bit k / 1023: round(reading * 1023) recovers k)"},
            "max": num("The largest reading (rounded as the readings)"),
            "detected": {"type": "boolean", "description": "Whether a reading reached the detection threshold (the avoidance module acts)"},
        },
    )
    command = obj(
        "khepera.WheelCommand",
        "The wheel speeds commanded in a control step, in Khepera speed units (1 unit = 8 mm/s)",
        {"left": integer("Left wheel"), "right": integer("Right wheel")},
    )
    reward = obj(
        "khepera.Reward",
        "The reinforcement of a control step's move (section 1.2 of the paper)",
        {
            "value": integer("-1 collision, 0 neither, +1 avoiding"),
            "name": {"type": "string", "enum": ["negative", "zero", "positive"], "description": "The signal's name"},
            "counted": {"type": "boolean", "description": "Whether the move counts in the indicators (avoidance moves only)"},
        },
    )
    behaviour = obj(
        "khepera.Behaviour",
        "Which behaviour acted in a control step",
        {
            "behaviour": {"type": "string", "enum": ["forward", "avoidance"], "description": "The behaviour's name"},
            "avoidance": integer("1 when the avoidance module acted, 0 for the forward behaviour (for plots)", 0),
        },
    )
    learner = obj(
        "khepera.LearnerState",
        "The avoidance module's state after a control step",
        {
            "name": {"type": "string", "description": "Learner or controller name (e.g. qtable, som, braitenberg)"},
            "phase": {"type": "string", "enum": ["run", "learning", "test"], "description": "run: a fixed controller or frozen model; learning; test after learning"},
            "iterations": integer("Real moves learned from so far", 0),
            "updates": integer("Learning updates so far (hypothetical and generalised ones included)", 0),
            "explore": {"type": "boolean", "description": "Whether exploration was on"},
            "q_value": {"type": ["number", "null"], "description": "The Q value the learner holds for the performed command in the step's situation, after the step's learning update; null for fixed controllers and the competitive MLP"},
            "unit": {"type": ["integer", "null"], "description": "Where q_value is held: Q-KOHON's winning neuron (0-15), QCON's network per action (0-24), a table entry (25 * situation code + action); null with q_value", "minimum": 0},
        },
    )
    indicators = obj(
        "khepera.Indicators",
        "The paper's running indicators after a control step",
        {
            "l_plus": num("L+: avoiding moves / avoidance moves"),
            "l_minus": num("L-: collision moves / avoidance moves"),
            "g": num("G: nearest approach per avoidance move"),
            "distance_mm": num("Net distance covered, mm"),
            "avoidance_moves": integer("Avoidance moves so far", 0),
            "steps": integer("Control steps so far", 0),
            "positive": integer("Moves reinforced +1", 0),
            "negative": integer("Moves reinforced -1", 0),
            "encounters": integer("Obstacle encounters", 0),
        },
    )
    return [sensors, command, reward, behaviour, learner, indicators]


def main():
    for schema in [scene_update(), frame_transform(), pose_in_frame(), *khepera()]:
        path = HERE / f"{schema['title']}.json"
        path.write_text(json.dumps(schema, indent=2) + "\n")


if __name__ == "__main__":
    main()
