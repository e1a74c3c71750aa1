//! The real-time control loop: sense, arbitrate, decide (and learn), act, once per period, on
//! a deadline grid, the step itself left to the step kernel ([`qlearn::Episode`]); an
//! [`Observer`] sees every scored move (to record it).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use qlearn::{
    Arbiter, Behaviour, Controller, Episode, Indicators, Learner, Move, Observer, Reward,
    RewardConfig, Situation, StepOutcome, WheelCommand,
};

use crate::error::RobotError;
use crate::protocol::MAX_SPEED;
use crate::robot::Robot;
use crate::timing::{Percentiles, Samples};

/// The avoidance module the loop drives when something is detected.
pub enum Avoider<'a> {
    /// A fixed controller (Braitenberg, random).
    Fixed(&'a mut (dyn Controller + Send)),
    /// A learner: greedy, or exploring and learning online from each reinforcement.
    Learner {
        /// The learner.
        learner: &'a mut (dyn Learner + Send + 'static),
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

    /// The learner, if the avoidance module is one (learning or not).
    pub fn learner(&self) -> Option<&(dyn Learner + 'static)> {
        match self {
            Self::Fixed(_) => None,
            Self::Learner { learner, .. } => Some(&**learner),
        }
    }

    /// Whether the module learns (and explores) online.
    pub fn learns(&self) -> bool {
        matches!(self, Self::Learner { learn: true, .. })
    }

    /// Scores `done` in `episode` (the step kernel), teaching it to the learner if the module
    /// learns online (the kernel teaches avoidance moves only, and counts the updates).
    fn score(
        &mut self,
        episode: &mut Episode,
        done: &Move,
        next: &Situation,
        forward_mm: f32,
    ) -> StepOutcome {
        match self {
            Self::Learner {
                learner,
                learn: true,
            } => episode.learn(done, next, forward_mm, &mut **learner),
            _ => episode.outcome(done, next, forward_mm),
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
    /// Stop when the next cycle would start this long after the first, however many cycles
    /// overran: a wall-clock bound (the run then lasts at most this plus one cycle and the
    /// final stop). `None`: no bound.
    pub time_limit: Option<Duration>,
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
            time_limit: None,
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
    /// The stop flag was set (a signal, Ctrl-C), or the robot abandoned a command because of
    /// it ([`RobotError::Interrupted`]).
    Interrupted,
    /// The robot failed (the link, or invalid readings).
    Failed(RobotError),
    /// The observer failed (a recording could not be written).
    ObserverFailed(ObserverError),
}

impl Ending {
    /// `completed`, `interrupted` or `failed`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Interrupted => "interrupted",
            Self::Failed(_) | Self::ObserverFailed(_) => "failed",
        }
    }
}

/// What the loop's observer reports when it fails.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// One scored move, as the loop shows it to its observer (an
/// `impl Observer<CycleRecord, Error = ObserverError>`, with the learner after this move's
/// learning update and after it chose the next move; none for a fixed controller): the move
/// commanded in one cycle, scored when the next cycle sensed where it led.
///
/// The observer runs in the cycle that scored the move, after that cycle's speed command was
/// acknowledged: outside the latency and compute measurements, inside the cycle (a slow
/// observer makes overruns). An error ends the loop, which then stops the wheels.
#[derive(Debug, Clone, Copy)]
pub struct CycleRecord {
    /// The move's number, from 1. The loop's robot time is the cycle index times the period
    /// (not wall time): move `k` starts at `(k - 1) × period` and ends at `k × period`.
    pub step: u64,
    /// Robot time at the move's end, ns: `step × period`.
    pub end_ns: u64,
    /// The readings the move acted on.
    pub situation: Situation,
    /// The readings it led to (those of the cycle that scored it).
    pub next: Situation,
    /// The command sent (clamped to the robot's range).
    pub command: WheelCommand,
    /// The behaviour that chose it.
    pub behaviour: Behaviour,
    /// Its reinforcement.
    pub reward: Reward,
    /// The position counters (left, right; pulses) when the move was commanded and when it
    /// was scored: what odometry ([`crate::Odometry`]) integrates.
    pub counters: [[i32; 2]; 2],
    /// The indicators with this move counted.
    pub indicators: Indicators,
    /// Learning updates so far, this move's included.
    pub updates: u64,
    /// Whether the avoidance module learns (and explores) online.
    pub learning: bool,
}

/// Watches nothing: a run without a recording.
impl Observer<CycleRecord> for () {
    type Error = ObserverError;

    fn step(&mut self, _: &CycleRecord, _: Option<&dyn Learner>) -> Result<(), ObserverError> {
        Ok(())
    }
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
    /// The observer (a recording), after the speed command: not part of
    /// the latency. No samples without an observer, nor in the first cycle (nothing scored).
    pub observe: Percentiles,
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
/// position counters; score the previous move (the step kernel, [`Episode`]: reinforcement and
/// indicators; then learning); choose the behaviour; send the wheel speeds. Deadlines are
/// `start + k × period`, so the loop does not drift; a cycle that overruns is counted and the
/// deadlines it missed are skipped.
///
/// `stop` is read between every two pieces of a cycle's work (sensing, scoring and learning,
/// deciding, commanding, observing), so once it is set no further piece starts and no speed
/// command but the stop is sent. The wheels are stopped also when a panic unwinds through the
/// loop ([`StopGuard`]).
///
/// `observer` (`&mut ()` for none) sees each scored move ([`CycleRecord`]) after the cycle's
/// speed command was acknowledged (so outside the latency and compute windows; its own time is
/// [`CycleStats::observe`]). An observer error ends the loop like a robot failure
/// ([`Ending::ObserverFailed`]), and the wheels are stopped. If the speed command of the
/// cycle that scored a move fails, the loop stops the wheels first and shows the observer
/// that move afterwards (an observer error then is dropped: the robot's is the ending).
pub fn run<O: Observer<CycleRecord, Error = ObserverError> + ?Sized>(
    robot: &mut dyn Robot,
    avoider: &mut Avoider<'_>,
    config: &ControlConfig,
    stop: &AtomicBool,
    observer: &mut O,
) -> ControlReport {
    // From here on the wheels are stopped however the loop ends: normally below, or by the
    // guard's drop while a panic (a learner's, an observer's) unwinds through this frame.
    let mut robot = StopGuard::new(robot);
    let (mut jitter, mut latency, mut compute, mut observe) = (
        Samples::new(),
        Samples::new(),
        Samples::new(),
        Samples::new(),
    );
    let mut timing = CycleStats::default();
    let mut episode = Episode::new(config.arbiter, config.reward);
    let period_ns = u64::try_from(config.period.as_nanos()).unwrap_or(u64::MAX);
    let mut moves = 0u64;
    // The move commanded last cycle and the counters when it was.
    let mut previous: Option<(Move, [i32; 2])> = None;
    // A scored move the observer has not seen because the loop broke off to stop the wheels.
    let mut unobserved: Option<CycleRecord> = None;
    let stopped = || stop.load(Ordering::Relaxed);
    let mut deadline = Instant::now();
    let first = deadline;
    let ending = loop {
        if config.cycles.is_some_and(|n| timing.cycles >= n)
            || config
                .time_limit
                .is_some_and(|limit| deadline.duration_since(first) >= limit)
        {
            break Ending::Completed;
        }
        if !sleep_until(deadline, stop) {
            break Ending::Interrupted;
        }
        let woke = Instant::now();
        jitter.push(woke.saturating_duration_since(deadline));
        timing.cycles = timing.cycles.saturating_add(1);

        // The stop flag is read between every two pieces of the cycle's work (sensing,
        // scoring and learning, deciding, commanding, recording), so a signal waits for at
        // most the piece under way, never for the rest of the cycle; a move already scored
        // is still shown to the observer, after the stop.
        let sensed = robot
            .proximity()
            .and_then(|s| robot.position().map(|p| (s, p)));
        let (situation, counters) = match sensed {
            Ok(v) => v,
            Err(e) => break failed(e),
        };
        if stopped() {
            break Ending::Interrupted;
        }
        let thinking = Instant::now();
        let mut scored = None;
        if let Some((done, start)) = previous {
            let forward_mm = mean_travel(start, counters) * robot.mm_per_pulse();
            let outcome = avoider.score(&mut episode, &done, &situation, forward_mm);
            moves = moves.saturating_add(1);
            scored = Some(CycleRecord {
                step: moves,
                end_ns: moves.saturating_mul(period_ns),
                situation: done.situation,
                next: situation,
                command: done.command,
                behaviour: done.behaviour,
                reward: outcome.reward,
                counters: [start, counters],
                indicators: outcome.indicators,
                updates: outcome.updates,
                learning: avoider.learns(),
            });
        }
        if stopped() {
            unobserved = scored;
            break Ending::Interrupted;
        }
        let mut chosen = episode.decide(&situation, |s| avoider.decide(s));
        chosen.command = chosen.command.clamped(MAX_SPEED);
        compute.push(thinking.elapsed());
        if stopped() {
            unobserved = scored;
            break Ending::Interrupted;
        }
        if let Err(e) = robot.set_speeds(chosen.command) {
            unobserved = scored;
            break failed(e);
        }
        latency.push(woke.elapsed());
        if stopped() {
            unobserved = scored;
            break Ending::Interrupted;
        }
        if let Some(s) = &scored {
            let watching = Instant::now();
            let seen = observer.step(s, avoider.learner());
            observe.push(watching.elapsed());
            if let Err(e) = seen {
                break Ending::ObserverFailed(e);
            }
        }
        previous = Some((chosen, counters));

        deadline += config.period;
        let now = Instant::now();
        if now > deadline {
            timing.overruns = timing.overruns.saturating_add(1);
            while deadline < now {
                deadline += config.period;
                timing.skipped = timing.skipped.saturating_add(1);
            }
        }
    };
    // Stop the wheels whatever happened; a failed link may still take this one command, and
    // an interrupted serial robot sends it within its stop budget.
    let stopped = robot.stop();
    if let Some(s) = &unobserved {
        // The robot's failure (or the stop flag) is the ending; a failing observer has
        // nothing to add to it.
        let _ = observer.step(s, avoider.learner());
    }
    timing.jitter = jitter.percentiles();
    timing.latency = latency.percentiles();
    timing.compute = compute.percentiles();
    timing.observe = observe.percentiles();
    ControlReport {
        ending,
        timing,
        indicators: *episode.indicators(),
        updates: episode.updates(),
        stopped,
    }
}

/// The robot of a running loop, whose wheels are stopped when the guard is dropped without
/// [`StopGuard::stop`] having been called: while a panic unwinds through the loop (a learner,
/// an observer or the robot's own code panicking), the drop sends the stop (`D,0,0` on a
/// serial robot) before the thread ends. Where a panic aborts instead of unwinding, no drop
/// runs: [`crate::panic_stop`] covers that case.
pub struct StopGuard<'r> {
    robot: &'r mut dyn Robot,
    stopped: bool,
}

impl<'r> StopGuard<'r> {
    /// Guards `robot` from now on.
    pub fn new(robot: &'r mut dyn Robot) -> Self {
        Self {
            robot,
            stopped: false,
        }
    }

    /// Stops the wheels ([`Robot::stop`]) and says whether the stop was acknowledged; the
    /// guard then has nothing left to do.
    pub fn stop(mut self) -> Result<(), RobotError> {
        self.stopped = true;
        self.robot.stop()
    }
}

impl<'r> core::ops::Deref for StopGuard<'r> {
    type Target = dyn Robot + 'r;

    fn deref(&self) -> &Self::Target {
        &*self.robot
    }
}

impl core::ops::DerefMut for StopGuard<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut *self.robot
    }
}

impl Drop for StopGuard<'_> {
    fn drop(&mut self) {
        if !self.stopped {
            // Unwinding: nobody is left to hear whether the stop was acknowledged.
            let _ = self.robot.stop();
        }
    }
}

/// The ending a robot error makes: an abandoned command is the interrupt's doing.
fn failed(e: RobotError) -> Ending {
    match e {
        RobotError::Interrupted { .. } => Ending::Interrupted,
        e => Ending::Failed(e),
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

#[cfg(test)]
mod tests {
    use khepera_sim::{Arena, SimConfig};
    use qlearn::{Braitenberg, Experience};

    use super::*;
    use crate::SimRobot;

    /// The simulated robot, remembering every speed command, the stop included.
    struct Logged {
        sim: SimRobot,
        sent: Vec<WheelCommand>,
    }

    impl Robot for Logged {
        fn proximity(&mut self) -> Result<Situation, RobotError> {
            self.sim.proximity()
        }
        fn set_speeds(&mut self, command: WheelCommand) -> Result<(), RobotError> {
            self.sent.push(command);
            self.sim.set_speeds(command)
        }
        fn position(&mut self) -> Result<[i32; 2], RobotError> {
            self.sim.position()
        }
    }

    fn robot() -> Logged {
        let arena = Arena::resolve("a4").unwrap();
        Logged {
            sim: SimRobot::new(&arena, SimConfig::default(), 2, None).unwrap(),
            sent: Vec::new(),
        }
    }

    /// A closure as an observer.
    struct Watch<F>(F);

    impl<F> Observer<CycleRecord> for Watch<F>
    where
        F: FnMut(&CycleRecord, Option<&dyn Learner>) -> Result<(), ObserverError>,
    {
        type Error = ObserverError;

        fn step(&mut self, r: &CycleRecord, l: Option<&dyn Learner>) -> Result<(), ObserverError> {
            (self.0)(r, l)
        }
    }

    /// The Braitenberg vehicle driving `robot` for 30 cycles of 1 ms, watched by `observer`.
    fn braitenberg_for_30_cycles(
        robot: &mut Logged,
        observer: &mut impl Observer<CycleRecord, dyn Learner, Error = ObserverError>,
    ) -> ControlReport {
        let config = ControlConfig::new(Duration::from_millis(1), Some(30));
        let mut braitenberg = Braitenberg::default();
        run(
            robot,
            &mut Avoider::Fixed(&mut braitenberg),
            &config,
            &AtomicBool::new(false),
            observer,
        )
    }

    #[test]
    fn the_observer_sees_every_scored_move_at_robot_time() {
        let mut robot = robot();
        // Step, end time, command, counters, the indicators' steps.
        type Seen = (u64, u64, WheelCommand, [[i32; 2]; 2], u32);
        let mut seen: Vec<Seen> = Vec::new();
        let mut observer = Watch(|r: &CycleRecord, learner: Option<&dyn Learner>| {
            assert!(learner.is_none() && !r.learning);
            seen.push((r.step, r.end_ns, r.command, r.counters, r.indicators.steps));
            Ok(())
        });
        let report = braitenberg_for_30_cycles(&mut robot, &mut observer);
        assert!(matches!(report.ending, Ending::Completed));
        // The last cycle's move is never scored.
        assert_eq!(seen.len(), 29);
        assert_eq!(report.timing.observe.samples, 29);
        for (k, &(step, end_ns, command, counters, steps)) in seen.iter().enumerate() {
            let k = k as u64 + 1;
            assert_eq!((step, end_ns, u64::from(steps)), (k, k * 1_000_000, k));
            // The command the cycle before sent, and the counters chain move to move.
            assert_eq!(command, robot.sent[k as usize - 1]);
            if k > 1 {
                assert_eq!(counters[0], seen[k as usize - 2].3[1]);
            }
        }
        assert_eq!(robot.sent.last(), Some(&WheelCommand::STOP));
    }

    #[test]
    fn an_observer_error_ends_the_loop_with_the_wheels_stopped() {
        let mut robot = robot();
        let mut observer = Watch(|r: &CycleRecord, _: Option<&dyn Learner>| {
            if r.step == 5 {
                return Err("disk full".into());
            }
            Ok(())
        });
        let report = braitenberg_for_30_cycles(&mut robot, &mut observer);
        match &report.ending {
            Ending::ObserverFailed(e) => assert_eq!(e.to_string(), "disk full"),
            other => panic!("ended {other:?}"),
        }
        assert!(report.stopped.is_ok());
        // Move 5 is scored in cycle 6, after cycle 6's command; then the stop.
        assert_eq!(report.timing.cycles, 6);
        assert_eq!(robot.sent.len(), 7);
        assert_eq!(robot.sent.last(), Some(&WheelCommand::STOP));
    }

    /// A learner that always drives forward, and learns by `on_learn(k)` at its k-th update
    /// (from 1): a panic, or the stop flag set as a signal would.
    struct Scripted {
        learned: u32,
        on_learn: fn(u32, &AtomicBool),
        flag: std::sync::Arc<AtomicBool>,
    }

    impl Learner for Scripted {
        fn act(&mut self, _: &Situation, _: bool) -> WheelCommand {
            WheelCommand::new(5, 5)
        }
        fn learn(&mut self, _: &Experience) -> u32 {
            self.learned += 1;
            (self.on_learn)(self.learned, &self.flag);
            1
        }
        fn memory(&self) -> qlearn::Memory {
            qlearn::Memory::Connections(0)
        }
        fn iterations(&self) -> u32 {
            self.learned
        }
    }

    /// A robot that always sees an obstacle on the right, so that every move is the
    /// learner's (avoidance) and every cycle after the first learns.
    struct Obstacle(Vec<WheelCommand>);

    impl Robot for Obstacle {
        fn proximity(&mut self) -> Result<Situation, RobotError> {
            Ok([0.0, 0.0, 0.0, 0.0, 0.6, 0.3, 0.0, 0.0])
        }
        fn set_speeds(&mut self, command: WheelCommand) -> Result<(), RobotError> {
            self.0.push(command);
            Ok(())
        }
        fn position(&mut self) -> Result<[i32; 2], RobotError> {
            Ok([0, 0])
        }
    }

    fn run_scripted(robot: &mut Obstacle, on_learn: fn(u32, &AtomicBool)) -> ControlReport {
        let flag = std::sync::Arc::new(AtomicBool::new(false));
        let mut learner = Scripted {
            learned: 0,
            on_learn,
            flag: std::sync::Arc::clone(&flag),
        };
        let config = ControlConfig::new(Duration::from_millis(1), Some(20));
        let mut avoider = Avoider::Learner {
            learner: &mut learner,
            learn: true,
        };
        run(robot, &mut avoider, &config, &flag, &mut ())
    }

    #[test]
    fn a_learner_that_panics_mid_run_leaves_the_wheels_stopped() {
        let mut robot = Obstacle(Vec::new());
        let unwound = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_scripted(&mut robot, |k, _| {
                if k == 4 {
                    panic!("a learner's bug");
                }
            })
        }));
        assert!(unwound.is_err(), "the panic reaches the caller");
        // Cycles 1 to 5 commanded the learner's move; the 4th update (cycle 5's) panicked,
        // and the guard stopped the wheels as the panic unwound.
        let forward = WheelCommand::new(5, 5);
        assert_eq!(
            robot.0,
            [vec![forward; 4], vec![WheelCommand::STOP]].concat()
        );
    }

    #[test]
    fn a_signal_during_learning_stops_before_the_next_command() {
        let mut robot = Obstacle(Vec::new());
        let report = run_scripted(&mut robot, |k, flag| {
            if k == 3 {
                flag.store(true, Ordering::Relaxed);
            }
        });
        assert!(matches!(report.ending, Ending::Interrupted));
        // Cycle 4 learned (its third update) and saw the flag: no command of its own, the
        // stop instead.
        assert_eq!(report.timing.cycles, 4);
        let forward = WheelCommand::new(5, 5);
        assert_eq!(
            robot.0,
            [vec![forward; 3], vec![WheelCommand::STOP]].concat()
        );
        assert_eq!(report.updates, 3);
        assert_eq!(report.indicators.steps, 3, "the scored move is counted");
    }
}
