//! The real-time control loop: sense, arbitrate, decide (and learn), act, once per period, on
//! a deadline grid.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use qlearn::{
    Arbiter, Behaviour, Controller, Experience, Indicators, Learner, RewardConfig, Situation,
    WheelCommand,
};

use crate::error::RobotError;
use crate::protocol::MAX_SPEED;
use crate::robot::{MM_PER_PULSE, Robot};
use crate::timing::{Percentiles, Samples};

/// The avoidance module the loop drives when something is detected.
pub enum Avoider<'a> {
    /// A fixed controller (Braitenberg, random).
    Fixed(&'a mut (dyn Controller + Send)),
    /// A learner: greedy, or exploring and learning online from each reinforcement.
    Learner {
        /// The learner.
        learner: &'a mut (dyn Learner + Send),
        /// Learn from every avoidance move (and explore while doing so).
        learn: bool,
    },
}

impl Avoider<'_> {
    fn decide(&mut self, situation: &Situation) -> WheelCommand {
        match self {
            Self::Fixed(c) => c.decide(situation),
            Self::Learner { learner, learn } => learner.act(situation, *learn),
        }
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        match self {
            Self::Learner {
                learner,
                learn: true,
            } => learner.learn(experience),
            _ => 0,
        }
    }
}

/// How the loop runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlConfig {
    /// The control period (the paper's action time is 200 ms).
    pub period: Duration,
    /// Stop after this many cycles; `None` runs until stopped.
    pub cycles: Option<u64>,
    /// The two-behaviour arbitration.
    pub arbiter: Arbiter,
    /// The reinforcement function.
    pub reward: RewardConfig,
}

impl ControlConfig {
    /// The paper's arbitration and reward at `period`, for `cycles` cycles.
    pub fn new(period: Duration, cycles: Option<u64>) -> Self {
        Self {
            period,
            cycles,
            arbiter: Arbiter::default(),
            reward: RewardConfig::default(),
        }
    }
}

/// Why the loop ended.
#[derive(Debug)]
pub enum Ending {
    /// It ran the configured number of cycles.
    Completed,
    /// The stop flag was set (Ctrl-C).
    Interrupted,
    /// The robot failed (the link, or invalid readings).
    Failed(RobotError),
}

/// Timing of the cycles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CycleStats {
    /// Cycles started.
    pub cycles: u64,
    /// Cycles whose work ran past the next deadline.
    pub overruns: u64,
    /// Deadlines skipped because of overruns (the grid keeps its phase; missed slots are not
    /// made up with back-to-back cycles).
    pub skipped: u64,
    /// Wake-up minus deadline.
    pub jitter: Percentiles,
    /// Wake-up to the speed command acknowledged: sensing, deciding, learning and acting.
    pub latency: Percentiles,
    /// Deciding and learning only, without the link.
    pub compute: Percentiles,
}

/// What a run of the loop gathered; complete even when it ended on an error.
#[derive(Debug)]
pub struct ControlReport {
    /// Why it ended.
    pub ending: Ending,
    /// Cycle timing.
    pub timing: CycleStats,
    /// The paper's indicators over the run.
    pub indicators: Indicators,
    /// Learning updates made (0 without learning).
    pub updates: u64,
    /// Whether the final `D,0,0` was acknowledged, or why not.
    pub stopped: Result<(), RobotError>,
}

/// Runs the control loop on the calling thread until `config.cycles` are done, `stop` is set
/// or the robot fails; then stops the wheels. Every cycle: read the proximity sensors and the
/// position counters; score the previous move (reinforcement, indicators, learning); choose
/// the behaviour; send the wheel speeds. Deadlines are `start + k × period`, so the loop does
/// not drift; a cycle that overruns is counted and the deadlines it missed are skipped.
pub fn run(
    robot: &mut dyn Robot,
    avoider: &mut Avoider<'_>,
    config: &ControlConfig,
    stop: &AtomicBool,
) -> ControlReport {
    let capacity = config.cycles.unwrap_or(4096).min(1 << 20) as usize;
    let (mut jitter, mut latency, mut compute) = (
        Samples::with_capacity(capacity),
        Samples::with_capacity(capacity),
        Samples::with_capacity(capacity),
    );
    let mut timing = CycleStats::default();
    let mut indicators = Indicators::new();
    let mut updates = 0u64;
    let mut previous: Option<(Behaviour, Situation, WheelCommand, [i32; 2])> = None;
    let mut deadline = Instant::now();
    let ending = loop {
        if config.cycles.is_some_and(|n| timing.cycles >= n) {
            break Ending::Completed;
        }
        if !sleep_until(deadline, stop) {
            break Ending::Interrupted;
        }
        let woke = Instant::now();
        jitter.push(woke.saturating_duration_since(deadline));
        timing.cycles += 1;

        let sensed = robot
            .proximity()
            .and_then(|s| robot.position().map(|p| (s, p)));
        let (situation, counters) = match sensed {
            Ok(v) => v,
            Err(e) => break Ending::Failed(e),
        };
        let thinking = Instant::now();
        if let Some((behaviour, before, action, start)) = previous {
            let forward_mm = mean_travel(start, counters) * MM_PER_PULSE;
            let reward = config.reward.reinforce(&before, &situation);
            indicators.record(behaviour, &before, reward, forward_mm);
            if behaviour == Behaviour::Avoidance {
                updates += u64::from(avoider.learn(&Experience {
                    situation: before,
                    action,
                    reward,
                    next: situation,
                }));
            }
        }
        let behaviour = config.arbiter.behaviour(&situation);
        let command = match behaviour {
            Behaviour::Forward => config.arbiter.forward,
            Behaviour::Avoidance => avoider.decide(&situation),
        }
        .clamped(MAX_SPEED);
        compute.push(thinking.elapsed());
        if let Err(e) = robot.set_speeds(command) {
            break Ending::Failed(e);
        }
        latency.push(woke.elapsed());
        previous = Some((behaviour, situation, command, counters));

        deadline += config.period;
        let now = Instant::now();
        if now > deadline {
            timing.overruns += 1;
            while deadline < now {
                deadline += config.period;
                timing.skipped += 1;
            }
        }
    };
    // Stop the wheels whatever happened; a failed link may still take this one command.
    let stopped = robot.stop();
    timing.jitter = jitter.percentiles();
    timing.latency = latency.percentiles();
    timing.compute = compute.percentiles();
    ControlReport {
        ending,
        timing,
        indicators,
        updates,
        stopped,
    }
}

/// The mean of the two counters' changes, pulses; wrapping, as the 32-bit counters do.
fn mean_travel(start: [i32; 2], end: [i32; 2]) -> f32 {
    let dl = end[0].wrapping_sub(start[0]);
    let dr = end[1].wrapping_sub(start[1]);
    (f64::from(dl) + f64::from(dr)) as f32 / 2.0
}

/// Sleeps until `deadline` in slices short enough to notice `stop`; false if stopped.
fn sleep_until(deadline: Instant, stop: &AtomicBool) -> bool {
    const SLICE: Duration = Duration::from_millis(50);
    loop {
        if stop.load(Ordering::Relaxed) {
            return false;
        }
        let now = Instant::now();
        if now >= deadline {
            return true;
        }
        std::thread::sleep((deadline - now).min(SLICE));
    }
}
