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
/// One control step, each step: `step.Step`: the readings it acted on (`sensors`), the
/// wheel command (`command`), its reinforcement (`reward`), which behaviour acted
/// (`behaviour`), the avoidance module's state (`learner`) and the running indicators L+,
/// L-, G and distance (`indicators`), at the step's end.
pub const STEP: &str = "/step";

/// Every channel, topic and schema name, in the order the recorder adds them.
pub const ALL: [(&str, &str); 5] = [
    (ARENA, "foxglove.SceneUpdate"),
    (ROBOT, "foxglove.SceneUpdate"),
    (TF, "foxglove.FrameTransform"),
    (POSE, "foxglove.PoseInFrame"),
    (STEP, "step.Step"),
];

/// The channels of recordings made before [`STEP`], one per part of a step, which the readers
/// still read ([`crate::read::messages`] also reads them out of [`STEP`]), with the field of
/// `/step` that holds each now.
pub mod before_step {
    /// The readings a step acted on: `sensors.Sensors`, at the step's start.
    pub const SENSORS: &str = "/sensors";
    /// The wheel command: `wheelcommand.WheelCommand`, at the step's start.
    pub const COMMAND: &str = "/command";
    /// The reinforcement of the move: `reward.Reward`, at the step's end.
    pub const REWARD: &str = "/reward";
    /// Which behaviour acted: `behaviour.Behaviour`, at the step's start.
    pub const BEHAVIOUR: &str = "/behaviour";
    /// The avoidance module's state: `learnerstate.LearnerState`, at the step's end.
    pub const LEARNER: &str = "/learner";
    /// The running indicators: `indicators.Indicators`, at the step's end.
    pub const INDICATORS: &str = "/indicators";

    /// Each of them, with its field in `/step`.
    pub const FIELDS: [(&str, &str); 6] = [
        (SENSORS, "sensors"),
        (COMMAND, "command"),
        (REWARD, "reward"),
        (BEHAVIOUR, "behaviour"),
        (LEARNER, "learner"),
        (INDICATORS, "indicators"),
    ];

    /// The field of `/step` that holds what `topic` held.
    pub fn field(topic: &str) -> Option<&'static str> {
        FIELDS.iter().find(|(t, _)| *t == topic).map(|(_, f)| *f)
    }
}
