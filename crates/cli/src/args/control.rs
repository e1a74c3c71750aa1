//! `khepera control` and `khepera serve`: a robot driven in real time, and the simulator
//! served as a virtual robot.

use std::path::PathBuf;

use clap::{ArgGroup, Args};

use super::ControllerArg;

/// `khepera control`.
#[derive(Debug, Args)]
pub struct ControlArgs {
    /// The robot: `sim` or `sim:ARENA` (the simulator in this process, one control step per
    /// cycle), or `serial:PATH[@BAUD]` (a Khepera, or `khepera serve --pty`, on a serial
    /// port; 8 data bits, no parity, 2 stop bits; BAUD one of 9600, 19200, 38400, 57600,
    /// 115200, default 9600), or `epuck:PATH[@BAUD]` (an e-puck over its advanced sercom
    /// protocol, Bluetooth or USB serial, or `khepera serve --pty --robot-model epuck`;
    /// default 115200).
    ///
    /// Examples: `sim:a4`, `serial:/dev/ttyUSB0@38400`, `serial:/dev/pts/4`,
    /// `epuck:/dev/rfcomm0`.
    #[arg(
        long,
        default_value = "sim:a4",
        value_name = "sim[:ARENA]|serial:PATH[@BAUD]|epuck:PATH[@BAUD]"
    )]
    pub robot: String,
    /// The avoidance controller, acting whenever a sensor reads 0.2 or more; otherwise the
    /// robot moves forward.
    #[arg(long, value_enum, default_value_t = ControllerArg::Braitenberg)]
    pub controller: ControllerArg,
    /// The model to run with `--controller model` (written by `khepera train --save`).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Learn online: the model explores and learns from the reinforcement of every avoidance
    /// move (the paper's +1 avoiding, -1 collision, 0 otherwise).
    #[arg(long)]
    pub learn: bool,
    /// With `--learn`, save the learned model here at the end (atomically: a crash never
    /// leaves half a file).
    #[arg(long, value_name = "FILE", requires = "learn")]
    pub save: Option<PathBuf>,
    /// The control period. Cycles start on a fixed grid (start + k × period); a cycle that
    /// runs past the next deadline is counted as an overrun.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..=60_000))]
    pub period_ms: u64,
    /// Stop after this many seconds of wall-clock time: the next cycle does not start past
    /// it, however many cycles overran (at most ceil(S / period) cycles run). Without it or
    /// `--cycles`, run until Ctrl-C, SIGTERM or SIGHUP.
    #[arg(long, value_name = "S", conflicts_with = "cycles")]
    pub duration_s: Option<f64>,
    /// Stop after exactly this many cycles, however long they take (deadlines skipped by
    /// overruns do not count): a run whose length does not depend on the machine's load.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub cycles: Option<u64>,
    /// How long to wait for each reply of a serial robot before flushing and retrying (3
    /// attempts per command).
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    pub reply_timeout_ms: u64,
    /// Seed of the simulator's noise, the start pose and the controllers' random choices.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The robot simulated by `--robot sim` (khepera1 or epuck).
    #[arg(long, default_value = "khepera1", value_name = "MODEL", value_parser = super::readings::parse_robot_model)]
    pub robot_model: khepera_sim::RobotModel,
    /// Drive with a `--model` learned for another robot (refused otherwise).
    #[arg(long)]
    pub allow_other_robot: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub remedies: super::remedy::RemedyArgs,
    /// Record the run as an MCAP file for Foxglove (`khepera trace` draws its path): every
    /// scored move's sensors, command, behaviour, reward, indicators and learner state, and
    /// a pose dead-reckoned from the wheels' position counters.
    ///
    /// Time is robot time: move k ends at k × period (the cycle grid, not wall time). The
    /// move of the last cycle is never scored, so N cycles record N - 1 moves. With a model,
    /// `/learner` carries its Q value for each move and the unit holding it, as `run --mcap`.
    ///
    /// The pose is odometry (53 mm wheel base, 0.08 mm per pulse), not a measurement: it
    /// starts at the simulator's start pose for `sim` (the path is drawn over the arena), and
    /// at the origin of an empty arena frame, heading +x, for a serial robot, which has no
    /// absolute pose. Wheel slip and pushes make it drift: the path is the robot's belief.
    ///
    /// The file is created before the robot moves (an unwritable path fails at once); the
    /// recording runs after each cycle's speed command, outside the measured latency. A
    /// recording error stops the robot (D,0,0) and ends the run with an error; the file is
    /// finished on every ending, Ctrl-C included, so what was recorded is kept.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// The run, live, every scored move as it happens (see --live).
    #[command(flatten)]
    pub live: super::live::LiveArgs,
}

/// `khepera serve`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("pace").args(["realtime", "lockstep"])))]
pub struct ServeArgs {
    /// Serve on a new pseudo-terminal; its path is the first line printed. (The only
    /// transport so far, and required so that a later one can be chosen explicitly.)
    #[arg(long, required = true)]
    pub pty: bool,
    /// A built-in arena (see `khepera arenas`) or the path of an arena TOML file.
    #[arg(long, default_value = khepera_lab::settings::DEFAULT_ARENA, value_name = "NAME|PATH")]
    pub arena: String,
    /// The simulator advances one control step every 200 ms of wall time, with the last
    /// commanded speeds, as a real robot moves on while its controller thinks (the default).
    #[arg(long)]
    pub realtime: bool,
    /// The simulator advances one control step per `D` (speed) command, whatever the time:
    /// fast, load-independent tests.
    #[arg(long)]
    pub lockstep: bool,
    /// Seed of the simulator's noise and of the start pose.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The robot simulated (khepera1 or epuck).
    #[arg(long, default_value = "khepera1", value_name = "MODEL", value_parser = super::readings::parse_robot_model)]
    pub robot_model: khepera_sim::RobotModel,
}
