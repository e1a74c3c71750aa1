//! The channels of one recording or live view, on their own [`foxglove::Context`], and what
//! turns a step into their messages ([`Channels`]): the same code feeds the MCAP file and the
//! WebSocket server.
//!
//! Each output has its own context, so that parallel recordings (several seeds at once) never
//! see each other's channels, and a throttled live view does not thin out the file.

use std::sync::Arc;

use foxglove::schemas::{
    FrameTransform, Pose as FoxPose, PoseInFrame, SceneEntity, SceneUpdate, Timestamp, Vector3,
};
use foxglove::{ChannelBuilder, Context, Encode, PartialMetadata, RawChannel};
use khepera_sim::Pose;
use qlearn::Behaviour;

use crate::encoding::encode_step;
use crate::messages;
use crate::recorder::RecordingInfo;
use crate::scene::{self, ARENA_FRAME, ROBOT_FRAME, RobotScene};
use crate::step::{Phase, Step};
use crate::topics;

/// The name of `phase` on `/step.learner`.
pub(crate) fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Run => "run",
        Phase::Learning => "learning",
        Phase::Test => "test",
    }
}

/// A channel for messages of type `T` (its schema and encoding `T`'s), logged as bytes the
/// caller encodes into its own reused buffer: the SDK's typed channel encodes into a fresh
/// 256 KiB stack buffer per message.
fn channel<T: Encode>(context: &Arc<Context>, topic: &str) -> Arc<RawChannel> {
    ChannelBuilder::new(topic)
        .context(context)
        .message_encoding(T::get_message_encoding())
        .schema(T::get_schema())
        .build_raw()
        .expect("the message encoding is set")
}

/// The channels of [`topics::ALL`] on one context, and the state that decides what a step
/// publishes (the rays' levels, the learner's name).
pub(crate) struct Channels {
    arena: Arc<RawChannel>,
    robot: Arc<RawChannel>,
    tf: Arc<RawChannel>,
    pose: Arc<RawChannel>,
    step: Arc<RawChannel>,
    /// The encoded message being logged, reused message after message.
    buf: Vec<u8>,
    /// The arena scene, published at time 0 (and again to a live view's new subscribers).
    arena_scene: SceneUpdate,
    robot_scene: RobotScene,
    /// Each ray's entity per level 0-10, built once (republished when a ray's level changes).
    rays: Vec<Vec<SceneEntity>>,
    /// The ray levels last published on `/robot`.
    lit: Option<[u8; 8]>,
    detection_threshold: f32,
    step_ns: u64,
    /// `/tf` and `/robot/pose` every this many steps (and at the start and the last step).
    pose_every: u64,
    /// Steps seen.
    steps: u64,
    /// The last step's pose and end, when it is not on `/tf` yet (the file's last step).
    unplaced: Option<(u64, Pose)>,
    /// The messages reused step after step (their strings are never rebuilt).
    transform: FrameTransform,
    pose_msg: PoseInFrame,
    step_msg: messages::Step,
    /// Messages logged.
    pub(crate) messages: u64,
    /// Per phase (indexed by [`Phase`]), with a reflex relieving the learner: the avoidance moves the reflex chose,
    /// and all the avoidance moves (the recording's reflex summary).
    pub(crate) reflex: [Option<(u32, u32)>; 3],
}

impl Channels {
    /// The channels of a recording described by `info`, on `context`, placing the robot on
    /// `/tf` and `/robot/pose` every `pose_every` steps (at least 1).
    pub(crate) fn new(context: &Arc<Context>, info: &RecordingInfo<'_>, pose_every: u32) -> Self {
        let robot_scene = RobotScene::new(info.sim.body.radius_mm, &info.sim.sensor);
        let rays = (0..robot_scene.ray_count())
            .map(|k| {
                (0..=10u8)
                    .map(|level| robot_scene.ray(k, level, scene::time(0)))
                    .collect()
            })
            .collect();
        let detection_threshold = info.config.arbiter.detection_threshold;
        let step_ns = step_ns(info.sim);
        Self {
            arena: channel::<SceneUpdate>(context, topics::ARENA),
            robot: channel::<SceneUpdate>(context, topics::ROBOT),
            tf: channel::<FrameTransform>(context, topics::TF),
            pose: channel::<PoseInFrame>(context, topics::POSE),
            step: channel::<messages::Step>(context, topics::STEP),
            buf: Vec::with_capacity(1024),
            arena_scene: scene::arena_scene(info.arena, scene::time(0)),
            robot_scene,
            rays,
            lit: None,
            detection_threshold,
            step_ns,
            pose_every: u64::from(pose_every.max(1)),
            steps: 0,
            unplaced: None,
            transform: FrameTransform {
                timestamp: None,
                parent_frame_id: ARENA_FRAME.into(),
                child_frame_id: ROBOT_FRAME.into(),
                translation: None,
                rotation: None,
            },
            pose_msg: PoseInFrame {
                timestamp: None,
                frame_id: ARENA_FRAME.into(),
                pose: None,
            },
            step_msg: messages::Step {
                sensors: messages::Sensors {
                    readings: [0.0; 8],
                    max: 0.0,
                    detected: false,
                },
                command: messages::WheelCommand { left: 0, right: 0 },
                reward: messages::Reward {
                    value: 0,
                    counted: false,
                },
                behaviour: messages::Behaviour {
                    avoidance: 0,
                    reflex: None,
                },
                learner: messages::LearnerState {
                    name: String::new(),
                    phase: phase_name(Phase::Run).into(),
                    iterations: 0,
                    updates: 0,
                    explore: false,
                    q_value: None,
                    unit: None,
                },
                indicators: messages::Indicators {
                    l_plus: 0.0,
                    l_minus: 0.0,
                    g: 0.0,
                    distance_mm: 0.0,
                    avoidance_moves: 0,
                    steps: 0,
                    positive: 0,
                    negative: 0,
                    encounters: 0,
                },
                pose: None,
            },
            messages: 0,
            reflex: [None; 3],
        }
    }

    /// The robot time of one control step, ns (the simulator's `control_step_s`, to the µs).
    pub(crate) fn step_ns(&self) -> u64 {
        self.step_ns
    }

    /// Logs `msg` on `channel` at `ns`, encoded into `buf`, when anything listens.
    fn log<T: Encode>(
        messages: &mut u64,
        buf: &mut Vec<u8>,
        channel: &RawChannel,
        msg: &T,
        ns: u64,
    ) {
        if channel.has_sinks() {
            buf.clear();
            msg.encode(buf).expect("a vector holds any message");
            *messages += 1;
            channel.log_with_meta(buf, PartialMetadata::with_log_time(ns));
        }
    }

    /// `/arena` at time `ns`.
    pub(crate) fn arena(&mut self, ns: u64) {
        let mut scene = self.arena_scene.clone();
        for e in &mut scene.entities {
            e.timestamp = Some(scene::time(ns));
        }
        Self::log(&mut self.messages, &mut self.buf, &self.arena, &scene, ns);
    }

    /// The learner's name on `/step.learner` from the next step on.
    pub(crate) fn name(&mut self, name: &str) {
        name.clone_into(&mut self.step_msg.learner.name);
    }

    /// The start at `ns`: the pose when known, the robot's body and every ray (unlit), as
    /// [`crate::Recorder::record_start`] says.
    pub(crate) fn start(&mut self, ns: u64, pose: Option<&Pose>) {
        if let Some(pose) = pose {
            self.pose(ns, pose);
        }
        self.body(ns);
        self.lit = None;
        self.rays(ns, [0; 8]);
    }

    /// The robot's body (entity `robot`) on `/robot` at `ns`.
    pub(crate) fn body(&mut self, ns: u64) {
        let body = self.robot_scene.body(scene::time(ns)).clone();
        Self::log(&mut self.messages, &mut self.buf, &self.robot, &body, ns);
    }

    /// Places the robot on `/tf` and `/robot/pose` at the last step, if that step's pose is
    /// not there yet (the end of a file).
    pub(crate) fn place_last(&mut self) {
        if let Some((ns, pose)) = self.unplaced.take() {
            self.pose(ns, &pose);
        }
    }

    /// Forgets the rays' levels: the next step republishes every ray.
    pub(crate) fn forget_rays(&mut self) {
        self.lit = None;
    }

    /// `/tf` and `/robot/pose` at `ns`, in metres.
    fn pose(&mut self, ns: u64, pose: &Pose) {
        let t = Some(scene::time(ns));
        let (x, y) = (scene::m(pose.x), scene::m(pose.y));
        let q = scene::yaw(f64::from(pose.heading));
        self.transform.timestamp = t;
        self.transform.translation = Some(Vector3 { x, y, z: 0.0 });
        self.transform.rotation = Some(q);
        Self::log(
            &mut self.messages,
            &mut self.buf,
            &self.tf,
            &self.transform,
            ns,
        );
        self.pose_msg.timestamp = t;
        self.pose_msg.pose = Some(FoxPose {
            position: Some(Vector3 { x, y, z: 0.0 }),
            orientation: Some(q),
        });
        Self::log(
            &mut self.messages,
            &mut self.buf,
            &self.pose,
            &self.pose_msg,
            ns,
        );
    }

    /// `/robot`: the rays whose level differs from the last published, one entity each.
    fn rays(&mut self, ns: u64, levels: [u8; 8]) {
        let last = self.lit;
        self.lit = Some(levels);
        let n = self.rays.len();
        let changed: [bool; 8] =
            std::array::from_fn(|k| k < n && last.is_none_or(|l| l[k] != levels[k]));
        if !changed.contains(&true) {
            return;
        }
        let t: Timestamp = scene::time(ns);
        let entities = levels
            .iter()
            .enumerate()
            .filter(|&(k, _)| changed[k])
            .map(|(k, &level)| {
                let mut e = self.rays[k][usize::from(level.min(10))].clone();
                e.timestamp = Some(t);
                e
            })
            .collect();
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        Self::log(&mut self.messages, &mut self.buf, &self.robot, &update, ns);
    }

    /// One step: its rays on `/robot` at its start (`end_ns` minus a step), its pose and
    /// `/step` at its end.
    pub(crate) fn step(&mut self, s: &Step) {
        let end = s.end_ns;
        let start = end.saturating_sub(self.step_ns);
        let levels = match self.lit {
            Some(lit) => follow(lit, &s.situation),
            None => RobotScene::levels(&s.situation),
        };
        self.rays(start, levels);
        self.steps += 1;
        self.unplaced = None;
        if let Some(pose) = &s.pose {
            if self.steps.is_multiple_of(self.pose_every) {
                self.pose(end, pose);
            } else {
                self.unplaced = Some((end, *pose));
            }
        }
        let avoidance = s.behaviour == Behaviour::Avoidance;
        if let Some(chose) = s.reflex {
            let moves = self.reflex[s.phase as usize].get_or_insert((0, 0));
            moves.0 += u32::from(chose);
            moves.1 += u32::from(avoidance);
        }
        let m = &mut self.step_msg;
        let max = s.situation.iter().copied().fold(0.0f32, f32::max);
        m.sensors = messages::Sensors {
            readings: s.situation,
            max,
            detected: max >= self.detection_threshold,
        };
        m.command = messages::WheelCommand {
            left: i32::from(s.command.left),
            right: i32::from(s.command.right),
        };
        m.reward = messages::Reward {
            value: i32::from(s.reward.sign()),
            counted: avoidance,
        };
        m.behaviour = messages::Behaviour {
            avoidance: u32::from(avoidance),
            reflex: s.reflex,
        };
        let i = &s.indicators;
        m.indicators = messages::Indicators {
            l_plus: i.l_plus(),
            l_minus: i.l_minus(),
            g: i.g(),
            distance_mm: i.distance_mm,
            avoidance_moves: i.avoidance_moves,
            steps: i.steps,
            positive: i.positive,
            negative: i.negative,
            encounters: i.encounters,
        };
        let l = &mut m.learner;
        let phase = phase_name(s.phase);
        if l.phase != phase {
            phase.clone_into(&mut l.phase);
        }
        l.iterations = s.iterations;
        l.updates = s.updates;
        l.explore = s.explore;
        l.q_value = s.q_value;
        l.unit = s.unit;
        m.pose = s.pose.map(|p| messages::Pose {
            x_mm: p.x,
            y_mm: p.y,
            heading: p.heading,
        });
        if self.step.has_sinks() {
            encode_step(&self.step_msg, &mut self.buf);
            self.messages += 1;
            self.step
                .log_with_meta(&self.buf, PartialMetadata::with_log_time(end));
        }
    }
}

/// The robot time of one control step of `sim`, ns (its `control_step_s`, to the µs).
pub(crate) fn step_ns(sim: &khepera_sim::SimConfig) -> u64 {
    ((f64::from(sim.control_step_s) * 1e6).round() as u64) * 1_000
}

/// How far, in tenths, a reading must move from its ray's published level before the ray is
/// republished at the reading's level ([`follow`]).
pub const RAY_HYSTERESIS_TENTHS: f32 = 0.8;

/// The ray levels after `lit` for `readings`: a ray follows its reading in tenths
/// ([`RobotScene::levels`]) once the reading is more than [`RAY_HYSTERESIS_TENTHS`] away from
/// the ray's level, so that noise at the boundary between two tenths does not republish the
/// ray every step. The readings themselves are on `/step.sensors`.
pub fn follow(lit: [u8; 8], readings: &[f32; 8]) -> [u8; 8] {
    let now = RobotScene::levels(readings);
    std::array::from_fn(|k| {
        let tenths = readings[k].clamp(0.0, 1.0) * 10.0;
        if (tenths - f32::from(lit[k])).abs() > RAY_HYSTERESIS_TENTHS {
            now[k]
        } else {
            lit[k]
        }
    })
}
