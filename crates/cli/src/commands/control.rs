//! `khepera control`: a controller driving a simulated or serial robot in real time, and
//! optionally recording it (`--mcap`) and serving it live (`--live`), [`record`].

#[cfg(debug_assertions)]
mod fault;
mod record;

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::{Context, bail};
use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::AnyLearner;
use khepera_lab::remedy::Remedies;
use khepera_lab::report::ModelReport;
use khepera_robot::control::{self, Avoider, ControlConfig, Ending};
use khepera_robot::{
    BAUD_RATES, ControlMeasures, ControlSummary, Dialect, LinkReport, LinkStats, Micros, Robot,
    STOP_BUDGET, SerialConfig, SerialRobot, SimRobot, open_port,
};
use khepera_sim::Pose;
use khepera_sim::{Arena, SimConfig};
use qlearn::rng::streams;
use qlearn::{Controller, RandomAvoider, SplitRng};
use serialport::TTYPort;

use crate::args::ControllerArg;
use crate::args::control::ControlArgs;
use crate::output;
use crate::signals::{Interrupted, Signals};
use record::{ControlRecording, RecordedRun};

/// How long one read of the serial port waits: the serial robot notices an interrupt between
/// reads, so this bounds how late it does.
const READ_SLICE: Duration = Duration::from_millis(10);

/// Where the robot is.
#[derive(Debug, Clone, PartialEq, Eq)]
enum RobotSpec {
    Sim {
        arena: String,
    },
    Serial {
        path: String,
        baud: u32,
        dialect: Dialect,
    },
}

impl RobotSpec {
    fn parse(text: &str) -> anyhow::Result<Self> {
        if text == "sim" {
            return Ok(Self::Sim {
                arena: khepera_lab::settings::DEFAULT_ARENA.to_owned(),
            });
        }
        if let Some(arena) = text.strip_prefix("sim:") {
            if arena.is_empty() {
                bail!("--robot sim:ARENA needs an arena name or file");
            }
            return Ok(Self::Sim {
                arena: arena.to_owned(),
            });
        }
        let (dialect, rest) = match (text.strip_prefix("serial:"), text.strip_prefix("epuck:")) {
            (Some(rest), _) => (Dialect::Khepera, Some(rest)),
            (None, Some(rest)) => (Dialect::Epuck, Some(rest)),
            (None, None) => (Dialect::Khepera, None),
        };
        let scheme = if dialect == Dialect::Epuck {
            "epuck"
        } else {
            "serial"
        };
        let default_baud = if dialect == Dialect::Epuck {
            115_200
        } else {
            9600
        };
        if let Some(rest) = rest {
            let (path, baud) = match rest.rsplit_once('@') {
                Some((path, baud)) => {
                    let baud: u32 = baud
                        .parse()
                        .with_context(|| format!("baud rate `{baud}` is not a number"))?;
                    (path, baud)
                }
                None => (rest, default_baud),
            };
            if path.is_empty() {
                bail!("--robot {scheme}:PATH needs a device path");
            }
            if !BAUD_RATES.contains(&baud) {
                bail!("baud rate {baud} is not one the link offers ({BAUD_RATES:?})");
            }
            return Ok(Self::Serial {
                path: path.to_owned(),
                baud,
                dialect,
            });
        }
        bail!("--robot `{text}`: expected sim, sim:ARENA, serial:PATH[@BAUD] or epuck:PATH[@BAUD]")
    }

    fn describe(&self) -> String {
        match self {
            Self::Sim { arena } => format!("sim:{arena}"),
            Self::Serial {
                path,
                baud,
                dialect: Dialect::Khepera,
            } => format!("serial:{path}@{baud}"),
            Self::Serial { path, baud, .. } => format!("epuck:{path}@{baud}"),
        }
    }
}

/// `control`'s arguments, resolved.
struct ControlSettings {
    robot: RobotSpec,
    controller: ControllerArg,
    model: Option<PathBuf>,
    learn: bool,
    save: Option<PathBuf>,
    period: Duration,
    cycles: Option<u64>,
    /// `--duration-s`, a wall-clock bound as well as a number of cycles.
    duration: Option<Duration>,
    serial: SerialConfig,
    seed: u64,
    robot_model: khepera_sim::RobotModel,
    allow_other_robot: bool,
    json: bool,
    mcap: Option<PathBuf>,
    remedies: Remedies,
    /// The drift fixes of the recipe (`--recipe`), for a reflexive model.
    steady: qlearn::Steady,
    live: Option<khepera_record::LiveOptions>,
}

impl ControlSettings {
    fn resolve(args: ControlArgs) -> anyhow::Result<Self> {
        if args.model.is_some() && args.controller != ControllerArg::Model {
            bail!("--model goes with --controller model");
        }
        if args.learn && args.controller != ControllerArg::Model {
            bail!("--learn needs a learner: use --controller model --model FILE");
        }
        if args.remedies.explicit_reflex() && args.controller != ControllerArg::Model {
            bail!("--reflexes relieves a learner: use it with --controller model --model FILE");
        }
        let period = Duration::from_millis(args.period_ms);
        let (cycles, duration) = match args.duration_s {
            None => (args.cycles, None),
            Some(s) if s.is_finite() && s > 0.0 && s <= 1e7 => (
                Some((s * 1000.0 / args.period_ms as f64).ceil().max(1.0) as u64),
                Some(Duration::from_secs_f64(s)),
            ),
            Some(s) => bail!("--duration-s must be a positive number of seconds, not {s}"),
        };
        let robot = RobotSpec::parse(&args.robot)?;
        let baud = match &robot {
            RobotSpec::Serial { baud, .. } => *baud,
            RobotSpec::Sim { .. } => 9600,
        };
        // Checked before the robot moves, so that a learned model is never lost to a bad
        // `--save`, and no output overwrites the model or the arena it runs with.
        let mut files = super::outputs::Files::default();
        files.input("--model", args.model.as_deref());
        if let RobotSpec::Sim { arena } = &robot {
            files.arena_of("--robot", arena);
        }
        // A failed run saves its model as `NAME.partial`, which must not hold an earlier one.
        match args.learn {
            true => files.recording("--save", args.save.as_deref())?,
            false => files.output("--save", args.save.as_deref())?,
        }
        files.recording("--mcap", args.mcap.as_deref())?;
        files.distinct()?;
        Ok(Self {
            robot,
            controller: args.controller,
            model: args.model,
            learn: args.learn,
            save: args.save,
            period,
            cycles,
            duration,
            serial: SerialConfig {
                reply_timeout: Duration::from_millis(args.reply_timeout_ms),
                attempts: 3,
                idle_gap: SerialConfig::idle_gap_for(baud),
            },
            seed: args.seed,
            robot_model: args.robot_model,
            allow_other_robot: args.allow_other_robot,
            json: args.json,
            mcap: args.mcap,
            remedies: args.remedies.remedies(),
            steady: args.remedies.settings().steady,
            live: args.live.options()?,
        })
    }
}

/// The robot, concretely, so that its link statistics can be reported.
enum RobotHandle {
    /// The simulator, its arena and where it started.
    Sim {
        robot: Box<SimRobot>,
        arena: Box<Arena>,
        start: Pose,
    },
    Serial(Box<SerialRobot<TTYPort>>),
}

impl RobotHandle {
    /// Connects to the robot; a serial robot abandons any wait for a reply once `stop` is set.
    fn connect(settings: &ControlSettings, stop: &Arc<AtomicBool>) -> anyhow::Result<Self> {
        match &settings.robot {
            RobotSpec::Sim { arena } => {
                let arena = crate::args::resolve_arena("arena", arena)?;
                // The same start pose as `khepera run` with this seed.
                let start = RunConfig::new(arena.clone(), settings.seed).start_pose()?;
                let robot =
                    SimRobot::new(&arena, sim_config(settings), settings.seed, Some(start))?;
                Ok(Self::Sim {
                    robot: Box::new(robot),
                    arena: Box::new(arena),
                    start,
                })
            }
            RobotSpec::Serial {
                path,
                baud,
                dialect,
            } => {
                let port = open_port(path, *baud, READ_SLICE.min(settings.serial.reply_timeout))?;
                if cfg!(panic = "abort") {
                    // No drop guard runs where a panic aborts: the hook writes `D,0,0` on a
                    // second handle of the port before the process ends.
                    let hook_port = port
                        .try_clone_native()
                        .with_context(|| format!("cannot open a second handle on {path}"))?;
                    khepera_robot::panic_stop::install(hook_port);
                }
                let name = match dialect {
                    Dialect::Khepera => "Khepera",
                    Dialect::Epuck => "e-puck",
                };
                let robot = SerialRobot::connect_dialect(
                    port,
                    settings.serial,
                    *dialect,
                    Some(Arc::clone(stop)),
                )
                .with_context(|| format!("no {name} answered on {path} at {baud} baud"))?;
                let v = robot.version();
                output::note(&format!(
                    "connected to {path}: BIOS {}, protocol {}",
                    v.bios, v.protocol
                ))?;
                Ok(Self::Serial(Box::new(robot)))
            }
        }
    }

    fn robot(&mut self) -> &mut (dyn Robot + Send) {
        match self {
            Self::Sim { robot, .. } => robot.as_mut(),
            Self::Serial(r) => r.as_mut(),
        }
    }

    fn link_stats(&self) -> Option<LinkStats> {
        match self {
            Self::Sim { .. } => None,
            Self::Serial(r) => Some(r.link_stats()),
        }
    }
}

/// The avoidance module, owned here so that a learned model can be saved after the run.
enum AvoiderHandle {
    Fixed(Box<dyn Controller + Send>),
    Model(Box<AnyLearner>),
    /// A learner with a fault injected by the tests ([`fault`]; debug builds only).
    #[cfg(debug_assertions)]
    Faulty(Box<fault::Faulty>),
}

impl AvoiderHandle {
    fn build(settings: &ControlSettings) -> anyhow::Result<Self> {
        Ok(match settings.controller {
            ControllerArg::Braitenberg => Self::Fixed(Box::new(
                khepera_lab::readings::Readings {
                    robot: settings.model(),
                    ..khepera_lab::readings::Readings::default()
                }
                .braitenberg(),
            )),
            ControllerArg::Random => Self::Fixed(Box::new(RandomAvoider::new(SplitRng::stream(
                settings.seed,
                streams::EXPLORATION,
            )))),
            ControllerArg::Model => {
                let Some(path) = &settings.model else {
                    bail!(
                        "--controller model needs --model FILE (written by `khepera train --save`)"
                    );
                };
                let learner =
                    AnyLearner::load_for(path, settings.model(), settings.allow_other_robot)
                        .with_context(|| format!("cannot load the model {}", path.display()))?;
                let learner = settings.remedies.reflexes.wrap_steady(
                    learner,
                    &Default::default(),
                    settings.steady,
                    settings.seed,
                );
                #[cfg(debug_assertions)]
                if let Some(f) = fault::Fault::from_env()? {
                    return Ok(Self::Faulty(Box::new(fault::Faulty::new(learner, f))));
                }
                Self::Model(Box::new(learner))
            }
        })
    }

    fn avoider(&mut self, learn: bool) -> Avoider<'_> {
        match self {
            Self::Fixed(c) => Avoider::Fixed(c.as_mut()),
            Self::Model(l) => Avoider::Learner {
                learner: l.as_mut(),
                learn,
            },
            #[cfg(debug_assertions)]
            Self::Faulty(l) => Avoider::Learner {
                learner: l.as_mut(),
                learn,
            },
        }
    }

    fn save(&self, path: &std::path::Path, robot: khepera_sim::RobotModel) -> anyhow::Result<()> {
        match self {
            Self::Fixed(_) => bail!("only a learner can be saved"),
            Self::Model(l) => Ok(l.save_for(path, robot)?),
            #[cfg(debug_assertions)]
            Self::Faulty(l) => Ok(l.learner().save_for(path, robot)?),
        }
    }
    /// The name on a recording's `/learner`: the learner's (`qtable`, `som`, ...) or the
    /// controller's.
    fn name(&self, settings: &ControlSettings) -> &'static str {
        match self {
            Self::Fixed(_) => controller_name(settings),
            Self::Model(l) => l.kind().name(),
            #[cfg(debug_assertions)]
            Self::Faulty(l) => l.learner().kind().name(),
        }
    }
}

/// Starts the `--mcap` recording and the `--live` view, before the robot moves.
impl ControlSettings {
    /// The robot driven: an `epuck:` link's e-puck, else `--robot-model`.
    fn model(&self) -> khepera_sim::RobotModel {
        match &self.robot {
            RobotSpec::Serial { dialect, .. } => dialect.model(),
            RobotSpec::Sim { .. } => self.robot_model,
        }
    }
}

/// The simulator configuration of `--robot sim`: the `--robot-model`'s.
fn sim_config(settings: &ControlSettings) -> SimConfig {
    settings.robot_model.sim_config()
}

fn start_recording(
    path: Option<&std::path::Path>,
    settings: &ControlSettings,
    config: &ControlConfig,
    robot: &RobotHandle,
    avoider: &AvoiderHandle,
) -> anyhow::Result<ControlRecording> {
    let unknown = record::unknown_arena();
    let sim = sim_config(settings);
    let (arena, sim, start) = match robot {
        RobotHandle::Sim { arena, start, .. } => (arena.as_ref(), Some(&sim), *start),
        RobotHandle::Serial(_) => (&unknown, None, unknown.starts[0]),
    };
    let model = match (&settings.model, avoider) {
        (Some(path), AvoiderHandle::Model(l)) => Some(ModelReport {
            path: path.clone(),
            learner: l.kind(),
        }),
        _ => None,
    };
    let run = RecordedRun {
        robot: &settings.robot.describe(),
        arena,
        sim,
        start,
        model: settings.model(),
        period: settings.period,
        name: avoider.name(settings),
        seed: settings.seed,
        controller: controller_name(settings),
        model_file: model,
        learn: settings.learn,
        cycles: settings.cycles,
        arbiter: config.arbiter,
        reward: config.reward,
    };
    ControlRecording::create(path, settings.live.as_ref(), &run)
}

/// Runs the control loop on its own thread and prints what it measured; an error (the link,
/// a signal, a failed stop, a failed recording) comes after the statistics, with a non-zero
/// exit (128 + the signal's number for a signal). Whatever ended the run, the motors are
/// stopped, the recording is finished and a model learned with `--learn --save` is saved.
pub fn execute(args: ControlArgs) -> anyhow::Result<()> {
    // First, so that no signal can end the process with the motors running.
    let signals = Signals::install()?;
    let settings = ControlSettings::resolve(args)?;
    let mut avoider = AvoiderHandle::build(&settings)?;
    let mut robot = RobotHandle::connect(&settings, signals.flag())?;
    let mut config = ControlConfig::new(settings.period, settings.cycles);
    config.time_limit = settings.duration;
    config.reward = settings.remedies.reward(config.reward)?;
    let recorded = settings.mcap.is_some() || settings.live.is_some();
    let mut recording = match recorded {
        true => Some(start_recording(
            settings.mcap.as_deref(),
            &settings,
            &config,
            &robot,
            &avoider,
        )?),
        false => None,
    };
    let stop: &AtomicBool = signals.flag();
    let joined = std::thread::scope(|scope| {
        let thread = std::thread::Builder::new()
            .name("control".to_owned())
            .spawn_scoped(scope, || {
                let mut avoid = avoider.avoider(settings.learn);
                match recording.as_mut() {
                    Some(observer) => {
                        control::run(robot.robot(), &mut avoid, &config, stop, observer)
                    }
                    None => control::run(robot.robot(), &mut avoid, &config, stop, &mut ()),
                }
            })
            .context("cannot start the control thread")?;
        anyhow::Ok(thread.join())
    })?;
    let report = match joined {
        Ok(report) => report,
        Err(payload) => return panicked(payload.as_ref(), &mut robot, recording),
    };
    // A run that failed (its link, or its recording) replaces no file that was there: its
    // recording stays in `NAME.partial` and its model is saved as `NAME.partial` beside
    // `--save`. A completed run, or one a signal ended, writes `--mcap` and `--save` themselves.
    let run_failed = matches!(report.ending, Ending::Failed(_) | Ending::ObserverFailed(_));
    // The recording is finished before anything else can fail.
    let recorded = recording.map(|r| {
        let (path, moves) = (r.path().map(std::path::Path::to_path_buf), r.moves());
        let failed = r.failed().map(str::to_owned);
        match run_failed {
            true => match r.finish_kept_partial() {
                Ok((summary, partial)) => (partial.or(path), moves, failed, Ok(summary)),
                Err(e) => (path, moves, failed, Err(e)),
            },
            false => (path, moves, failed, r.finish()),
        }
    });
    // Then what was learned, on every ending: the learner is whole between cycles.
    let saved = match (settings.learn, &settings.save) {
        (true, Some(path)) => {
            let target = match run_failed {
                true => khepera_files::partial_path(path)?,
                false => path.clone(),
            };
            let result = avoider.save(&target, settings.model());
            Some((target, result))
        }
        _ => None,
    };
    let signal = signals.received();
    let link = robot.link_stats();
    let mcap = recorded.as_ref().and_then(|(path, ..)| path.as_deref());
    // A failed print is reported once the robot's own ending (and the save) is dealt with.
    let summary = ControlSummary {
        robot: settings.robot.describe(),
        controller: controller_name(&settings),
        learn: settings.learn,
        period_ms: settings.period.as_secs_f64() * 1e3,
        signal: signal.map(|s| s.name()),
        mcap: mcap.map(std::path::Path::to_path_buf),
        link: link.map(LinkReport::from),
        measures: ControlMeasures::new(&report, mcap.is_some()),
    };
    let mut printed = if settings.json {
        output::json(&summary)
    } else {
        output::print(&report_table(&summary, settings.period))
    };
    if let Some((Some(path), moves, failed, finished)) = &recorded {
        let noted = match (finished, failed) {
            (Ok(_), None) if settings.json => Ok(()),
            (Ok(_), None) => output::note(&format!(
                "recording of {moves} moves ({} cycles) written to {}",
                report.timing.cycles,
                path.display()
            )),
            (Ok(_), Some(_)) => output::note(&format!(
                "the recording {} holds the {moves} moves recorded before it failed",
                path.display()
            )),
            (Err(e), _) => output::note(&format!("{e:#}")),
        };
        printed = printed.and(noted);
    }
    let cycles = report.timing.cycles;
    if let Some((path, result)) = &saved {
        let noted = match result {
            Ok(()) => output::note(&format!(
                "learned model saved to {} ({} learning updates in {cycles} cycles, run {})",
                path.display(),
                report.updates,
                report.ending.name()
            )),
            Err(e) => output::note(&format!(
                "the learned model could not be saved to {}: {e:#}",
                path.display()
            )),
        };
        printed = printed.and(noted);
    }
    let motors = match &report.stopped {
        Ok(()) => "motors stopped (D,0,0 acknowledged)".to_owned(),
        Err(e) => format!("D,0,0 was not acknowledged, the motors may still run: {e}"),
    };
    let ending =
        match report.ending {
            Ending::Failed(e) => Err(anyhow::Error::new(e)
                .context(format!("robot failed after {cycles} cycles; {motors}"))),
            Ending::ObserverFailed(e) => Err(anyhow::anyhow!(e).context(format!(
                "the recording failed after {cycles} cycles; {motors}"
            ))),
            Ending::Interrupted => {
                let Some(signal) = signal else {
                    bail!("interrupted after {cycles} cycles; {motors}")
                };
                let budget = if report.stopped.is_err() {
                    format!(" (tried for {} ms)", STOP_BUDGET.as_millis())
                } else {
                    String::new()
                };
                Err(anyhow::Error::new(Interrupted {
                    signal,
                    message: format!(
                        "interrupted by {} after {cycles} cycles; {motors}{budget}",
                        signal.describe()
                    ),
                }))
            }
            Ending::Completed => match report.stopped {
                Err(e) => Err(anyhow::Error::new(e)
                    .context("the run completed but the motors could not be stopped")),
                Ok(()) => match recorded {
                    Some((_, _, _, Err(e))) => {
                        Err(e.context("the run completed but its recording is incomplete"))
                    }
                    _ => Ok(()),
                },
            },
        };
    match saved {
        Some((path, Err(e))) if ending.is_ok() => Err(e.context(format!(
            "cannot save the learned model to {}",
            path.display()
        ))),
        _ => ending.and(printed),
    }
}

/// The end of a run whose control loop panicked. The loop's guard stopped the wheels while
/// the panic unwound; the stop is sent once more here, to say whether it is acknowledged. The
/// recording is finished (it holds the moves recorded before the panic); the learner, which
/// may have panicked half-way through an update, is not saved.
fn panicked(
    payload: &(dyn std::any::Any + Send),
    robot: &mut RobotHandle,
    recording: Option<ControlRecording>,
) -> anyhow::Result<()> {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".to_owned());
    let motors = match robot.robot().stop() {
        Ok(()) => "motors stopped (D,0,0 acknowledged)".to_owned(),
        Err(e) => format!("D,0,0 was not acknowledged, the motors may still run: {e}"),
    };
    if let Some(recording) = recording {
        let path = recording.path().map(std::path::Path::to_path_buf);
        let moves = recording.moves();
        let noted = match (recording.finish(), path) {
            (Ok(_), Some(path)) => output::note(&format!(
                "the recording {} holds the {moves} moves recorded before the panic",
                path.display()
            )),
            (Ok(_), None) => Ok(()),
            (Err(e), _) => output::note(&format!("{e:#}")),
        };
        // The panic is the error to report; a failed note cannot add to it.
        let _ = noted;
    }
    bail!("the control loop panicked: {message}; {motors}; no model was saved")
}

fn controller_name(settings: &ControlSettings) -> &'static str {
    match settings.controller {
        ControllerArg::Braitenberg => "braitenberg",
        ControllerArg::Random => "random",
        ControllerArg::Model => "model",
    }
}

/// The text of a control run's summary; `period` as the table names it (whole milliseconds).
fn report_table(s: &ControlSummary, period: Duration) -> String {
    let m = &s.measures;
    let i = &m.indicators;
    let rates = &i.rates;
    let row = |name: &str, p: &Micros| {
        format!(
            "{name:<34} {:>9} {:>9} {:>9}",
            format!("{:.0}", p.p50),
            format!("{:.0}", p.p99),
            format!("{:.0}", p.max)
        )
    };
    let mut text = format!(
        "{} on {}, period {} ms: {} cycles, {}\n\
         overruns {} ({} deadlines skipped)\n\n\
         {:<34} {:>9} {:>9} {:>9}\n{}\n{}\n{}{}\n\n\
         {:<34} {:>9.3}\n{:<34} {:>9.3}\n{:<34} {:>9.3}\n{:<34} {:>9.0}\n{:<34} {:>9}",
        s.controller,
        s.robot,
        period.as_millis(),
        m.cycles,
        m.ending,
        m.overruns,
        m.skipped_deadlines,
        "per cycle (µs)",
        "p50",
        "p99",
        "max",
        row("latency (sense, decide, act)", &m.latency_us),
        row("compute (decide, learn)", &m.compute_us),
        row("jitter (wake-up - deadline)", &m.jitter_us),
        match &m.record_us {
            Some(p) => format!("\n{}", row("recording (after the command)", p)),
            None => String::new(),
        },
        "L+  avoiding moves / t",
        rates.l_plus,
        "L-  collision moves / t",
        rates.l_minus,
        "G   nearest approach / t",
        rates.g,
        "distance covered (mm)",
        rates.distance_mm,
        "avoidance moves / steps",
        format!("{} / {}", i.avoidance_moves, i.steps),
    );
    if s.learn {
        text.push_str(&format!(
            "\n{:<34} {:>9}",
            "learning updates", m.learning_updates
        ));
    }
    if let Some(l) = &s.link {
        text.push_str(&format!(
            "\n{:<34} {:>9}\n{:<34} {:>9}\n{:<34} {:>9}\n{:<34} {:>9.3}",
            "link: commands completed",
            l.completed,
            "link: failed attempts",
            l.failed_attempts,
            "  garbled / timed out / i/o",
            format!("{} / {} / {}", l.garbled, l.timeouts, l.io_errors),
            "link: quality (valid replies)",
            l.quality,
        ));
    }
    text
}
