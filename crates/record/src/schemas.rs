//! The JSON Schemas of the channels, embedded from `schemas/` (written by
//! `schemas/generate.py`; the `foxglove.*` ones follow Foxglove's published schemas).

/// Every schema: name and JSON text.
pub const ALL: [(&str, &str); 9] = [
    (
        "foxglove.SceneUpdate",
        include_str!("../schemas/foxglove.SceneUpdate.json"),
    ),
    (
        "foxglove.FrameTransform",
        include_str!("../schemas/foxglove.FrameTransform.json"),
    ),
    (
        "foxglove.PoseInFrame",
        include_str!("../schemas/foxglove.PoseInFrame.json"),
    ),
    (
        "khepera.Sensors",
        include_str!("../schemas/khepera.Sensors.json"),
    ),
    (
        "khepera.WheelCommand",
        include_str!("../schemas/khepera.WheelCommand.json"),
    ),
    (
        "khepera.Reward",
        include_str!("../schemas/khepera.Reward.json"),
    ),
    (
        "khepera.Behaviour",
        include_str!("../schemas/khepera.Behaviour.json"),
    ),
    (
        "khepera.LearnerState",
        include_str!("../schemas/khepera.LearnerState.json"),
    ),
    (
        "khepera.Indicators",
        include_str!("../schemas/khepera.Indicators.json"),
    ),
];

/// The schema named `name`.
pub fn by_name(name: &str) -> Option<&'static str> {
    ALL.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}
