//! The e-puck's link (advanced sercom) against a misbehaving peer, as `serial_faults.rs` does
//! for the Khepera's: a scripted in-process e-puck drops, garbles or cuts replies, and the
//! robot must retry, give up with a clear error, and leave the motors stopped (its last
//! command `D,0,0`) whenever the link allows.

#[macro_use]
mod common;

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::{Commands, Fault, Peer, ScriptedPort, config, drive, silence_refuses_the_connection};
use khepera_robot::control::{self, Ending};
use khepera_robot::{Dialect, Robot, RobotError, SerialRobot};
use qlearn::{Braitenberg, WheelCommand};

/// A scripted e-puck.
fn scripted(script: impl FnMut(usize, &str) -> Fault + Send + 'static) -> (ScriptedPort, Commands) {
    ScriptedPort::new(Peer::Epuck, script)
}

fn connect(port: ScriptedPort) -> Result<SerialRobot<ScriptedPort>, RobotError> {
    SerialRobot::connect_dialect(port, config(), Dialect::Epuck, None)
}

fn last_command(commands: &Mutex<Vec<String>>) -> String {
    commands.lock().unwrap().last().cloned().unwrap_or_default()
}

#[test]
fn connect_asks_the_epuck_for_its_version() {
    let (port, commands) = scripted(|_, _| Fault::Answer);
    let robot = connect(port).expect("an e-puck answers");
    assert!(robot.version().bios.starts_with("Version 1.2.2"));
    assert_eq!(commands.lock().unwrap().as_slice(), ["V"]);

    silence_refuses_the_connection(Peer::Epuck, connect, 'V');
}

#[test]
fn readings_come_in_paper_order_scaled_and_speeds_go_out_in_steps() {
    let (port, commands) = scripted(|k, _| match k {
        1 => Fault::Drop,
        2 => Fault::Garble,
        _ => Fault::Answer,
    });
    let mut robot = connect(port).unwrap();
    let s = robot.proximity().expect("the third attempt succeeds");
    let full = khepera_sim::robot_model::EPUCK_FULL_SCALE_COUNTS;
    // ps0 is paper sensor 4 (front right), ps1 paper sensor 5.
    assert!((s[3] - 300.0 / full).abs() < 1e-6, "{s:?}");
    assert!((s[4] - 150.0 / full).abs() < 1e-6, "{s:?}");
    assert_eq!(s[0], 0.0);
    assert_eq!(robot.link_stats().failed_attempts, 2);
    robot.set_speeds(WheelCommand::new(10, -5)).unwrap();
    assert_eq!(robot.position().unwrap(), [100, 100]);
    assert!((robot.mm_per_pulse() - 0.125_66).abs() < 1e-4);
    assert_eq!(
        commands.lock().unwrap().as_slice(),
        ["V", "N", "N", "N", "D,500,-250", "Q"]
    );
}

fn run_loop(
    script: impl FnMut(usize, &str) -> Fault + Send + 'static,
    cycles: u64,
    stop_after: Option<Duration>,
) -> (control::ControlReport, Commands) {
    let (port, commands) = scripted(script);
    let mut robot = connect(port).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    if let Some(after) = stop_after {
        let flag = Arc::clone(&stop);
        std::thread::spawn(move || {
            std::thread::sleep(after);
            flag.store(true, std::sync::atomic::Ordering::SeqCst);
        });
    }
    let report = drive(&mut robot, Braitenberg::EPUCK, Some(cycles), &stop);
    (report, commands)
}

/// From command 30 on the e-puck meets every command but the stop with `fault` (its motor
/// board still listens): the run fails, and its last command is the stop.
fn fails_from_command_30_with_the_stop(fault: Fault) {
    let (report, commands) = run_loop(
        move |k, line| {
            if k >= 30 && line != "D,0,0" {
                fault
            } else {
                Fault::Answer
            }
        },
        1_000,
        None,
    );
    assert_matches!(report.ending, Ending::Failed(_));
    assert_eq!(last_command(&commands), "D,0,0");
}

#[test]
fn a_completed_run_ends_with_the_stop() {
    let (report, commands) = run_loop(|_, _| Fault::Answer, 20, None);
    assert_matches!(report.ending, Ending::Completed);
    assert_eq!(last_command(&commands), "D,0,0");
    // The vehicle turned away from the front-right obstacle: the left wheel slower.
    assert!(
        commands
            .lock()
            .unwrap()
            .iter()
            .any(|c| c.starts_with("D,") && c != "D,0,0")
    );
}

#[test]
fn persistent_garbage_ends_the_run_with_the_motors_stopped() {
    // From command 30 on, every reply but the stop's is garbled.
    fails_from_command_30_with_the_stop(Fault::Garble);
}

#[test]
fn silence_ends_the_run_with_the_stop_tried() {
    // The e-puck goes quiet after command 30 but for the stop.
    fails_from_command_30_with_the_stop(Fault::Drop);
}

#[test]
fn a_hang_up_mid_run_is_reported_and_stops_at_once() {
    let (report, commands) = run_loop(
        |k, _| if k >= 30 { Fault::Close } else { Fault::Answer },
        1_000,
        None,
    );
    assert_matches!(report.ending, Ending::Failed(_));
    // The port is gone: nothing more can reach the robot, and nothing was sent after.
    assert_eq!(commands.lock().unwrap().len(), 31);
}

#[test]
fn a_stop_request_ends_the_run_with_the_stop() {
    let (report, commands) = run_loop(
        |_, _| Fault::Answer,
        1_000_000,
        Some(Duration::from_millis(150)),
    );
    assert_matches!(report.ending, Ending::Interrupted);
    assert_eq!(last_command(&commands), "D,0,0");
}
