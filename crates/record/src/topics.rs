//! The channels of a recording: topic and schema name. Every message is protobuf (`protobuf`
//! message encoding) with its schema, a FileDescriptorSet (`protobuf` schema encoding): the
//! `foxglove.*` ones are Foxglove's well-known schemas, the others the project's own
//! ([`crate::messages`]). Lengths on the `foxglove.*` channels are in metres, angles in radians.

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
/// The readings a step acted on: `sensors.Sensors`.
pub const SENSORS: &str = "/sensors";
/// The wheel command: `wheelcommand.WheelCommand`.
pub const COMMAND: &str = "/command";
/// The reinforcement of the move: `reward.Reward`.
pub const REWARD: &str = "/reward";
/// Which behaviour acted: `behaviour.Behaviour`.
pub const BEHAVIOUR: &str = "/behaviour";
/// The avoidance module's state: `learnerstate.LearnerState`.
pub const LEARNER: &str = "/learner";
/// The running indicators L+, L-, G and distance: `indicators.Indicators`.
pub const INDICATORS: &str = "/indicators";

/// Every channel, topic and schema name, in the order the recorder adds them.
pub const ALL: [(&str, &str); 10] = [
    (ARENA, "foxglove.SceneUpdate"),
    (ROBOT, "foxglove.SceneUpdate"),
    (TF, "foxglove.FrameTransform"),
    (POSE, "foxglove.PoseInFrame"),
    (SENSORS, "sensors.Sensors"),
    (COMMAND, "wheelcommand.WheelCommand"),
    (REWARD, "reward.Reward"),
    (BEHAVIOUR, "behaviour.Behaviour"),
    (LEARNER, "learnerstate.LearnerState"),
    (INDICATORS, "indicators.Indicators"),
];
