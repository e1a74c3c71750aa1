//! The channels of a recording: topic and schema name. Every message is JSON (`json` message
//! encoding) with a JSON Schema (`jsonschema` schema encoding); lengths on the `foxglove.*`
//! channels are in metres, angles in radians.

/// The arena, once at time 0: `foxglove.SceneUpdate` in frame `arena` (walls and boxes as
/// cubes, cylinders as cylinders, polygons as triangle prisms).
pub const ARENA: &str = "/arena";
/// The robot: `foxglove.SceneUpdate`, frame-locked entities in frame `robot`: `robot` at the
/// start (body cylinder, heading arrow, the 8 sensor rays as a faint line list), and one entity
/// per sensor ray, `ray-0` to `ray-7` (a line list lit by the reading), republished at a step
/// when that ray's level changes.
pub const ROBOT: &str = "/robot";
/// `arena` → `robot`, each control step: `foxglove.FrameTransform`.
pub const TF: &str = "/tf";
/// The robot's pose in `arena`, each control step: `foxglove.PoseInFrame` (the path).
pub const POSE: &str = "/robot/pose";
/// The readings a step acted on: `khepera.Sensors`.
pub const SENSORS: &str = "/sensors";
/// The wheel command: `khepera.WheelCommand`.
pub const COMMAND: &str = "/command";
/// The reinforcement of the move: `khepera.Reward`.
pub const REWARD: &str = "/reward";
/// Which behaviour acted: `khepera.Behaviour`.
pub const BEHAVIOUR: &str = "/behaviour";
/// The avoidance module's state: `khepera.LearnerState`.
pub const LEARNER: &str = "/learner";
/// The running indicators L+, L-, G and distance: `khepera.Indicators`.
pub const INDICATORS: &str = "/indicators";

/// Every channel, topic and schema name, in the order the recorder adds them.
pub const ALL: [(&str, &str); 10] = [
    (ARENA, "foxglove.SceneUpdate"),
    (ROBOT, "foxglove.SceneUpdate"),
    (TF, "foxglove.FrameTransform"),
    (POSE, "foxglove.PoseInFrame"),
    (SENSORS, "khepera.Sensors"),
    (COMMAND, "khepera.WheelCommand"),
    (REWARD, "khepera.Reward"),
    (BEHAVIOUR, "khepera.Behaviour"),
    (LEARNER, "khepera.LearnerState"),
    (INDICATORS, "khepera.Indicators"),
];
