//! `khepera serve`: the simulator as a virtual Khepera on a pseudo-terminal.

use std::io::Read;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use anyhow::Context;
use khepera_lab::experiment::RunConfig;
use khepera_robot::{Dialect, Pace, SimRobot, VirtualRobot, open_pty};

use crate::args::control::ServeArgs;
use crate::output;

/// Serves until stdin closes (or the process is killed), then prints what it served.
pub fn execute(args: ServeArgs) -> anyhow::Result<()> {
    let arena = crate::args::resolve_arena("arena", &args.arena)?;
    let start = RunConfig::new(arena.clone(), args.seed).start_pose()?;
    let robot = SimRobot::new(
        &arena,
        args.robot_model.sim_config(),
        args.seed,
        Some(start),
    )?;
    let pace = if args.lockstep {
        Pace::Lockstep
    } else {
        Pace::Realtime {
            step: Duration::from_millis(200),
        }
    };
    // `_client` stays open for the whole run: without it the served side reads EIO whenever
    // no controller has the terminal open.
    let (mut served, _client, path) = open_pty().context("cannot create a pseudo-terminal")?;
    // The first line of stdout, flushed, so that a parent process can read it and connect.
    output::print(&path)?;
    output::note(&format!(
        "serving a virtual {} in `{}` ({}) on {path}; close stdin to stop",
        match args.robot_model {
            khepera_sim::RobotModel::Khepera1 => "Khepera",
            khepera_sim::RobotModel::Epuck => "e-puck",
        },
        arena.name,
        if args.lockstep {
            "lockstep: one control step per D command"
        } else {
            "realtime: one control step per 200 ms"
        }
    ))?;
    let stop = Arc::new(AtomicBool::new(false));
    let watcher = Arc::clone(&stop);
    std::thread::spawn(move || {
        let mut sink = [0u8; 256];
        let mut stdin = std::io::stdin().lock();
        while matches!(stdin.read(&mut sink), Ok(n) if n > 0) {}
        watcher.store(true, Ordering::SeqCst);
    });
    let mut virtual_robot = VirtualRobot::speaking(robot, pace, Dialect::of(args.robot_model));
    virtual_robot
        .serve(&mut served, &stop)
        .context("the pseudo-terminal failed")?;
    let s = virtual_robot.stats();
    let last = s
        .last_speeds
        .map_or("none".to_owned(), |c| format!("D,{},{}", c.left, c.right));
    output::print(&format!(
        "served {} commands ({} rejected), {} speed commands, {} control steps; last speed command {last}",
        s.commands, s.errors, s.speed_commands, s.steps
    ))?;
    Ok(())
}
