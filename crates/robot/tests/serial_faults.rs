//! Guards the serial robot and the control loop against a misbehaving link: a scripted
//! in-process peer drops, garbles, delays or cuts replies, and the robot must retry, give up
//! with a clear error, never panic, and leave the motors stopped when the link allows.

#[macro_use]
mod common;

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{Commands, Fault, Peer, ScriptedPort, config, drive, silence_refuses_the_connection};
use khepera_robot::control::{self, Ending};
use khepera_robot::{LinkFault, Robot, RobotError, SerialConfig, SerialRobot};
use qlearn::{Braitenberg, WheelCommand};

/// A scripted Khepera.
fn scripted(script: impl FnMut(usize, &str) -> Fault + Send + 'static) -> (ScriptedPort, Commands) {
    ScriptedPort::new(Peer::Khepera, script)
}

fn last_speed_command(commands: &Mutex<Vec<String>>) -> Option<String> {
    commands
        .lock()
        .unwrap()
        .iter()
        .rev()
        .find(|c| c.starts_with('D'))
        .cloned()
}

#[test]
fn connect_checks_the_version() {
    let (port, commands) = scripted(|_, _| Fault::Answer);
    let robot = SerialRobot::connect(port, config()).expect("a Khepera answers");
    assert_eq!(robot.version().bios, "5.02");
    assert_eq!(commands.lock().unwrap().as_slice(), ["B"]);

    // A peer that never answers B is not a Khepera: three attempts, then a named error.
    silence_refuses_the_connection(
        Peer::Khepera,
        |port| SerialRobot::connect(port, config()),
        'B',
    );
}

#[test]
fn a_dropped_or_garbled_reply_is_retried() {
    // Command 1 (the first N) is dropped, command 2 (its retry) garbled, command 3 answered.
    let (port, commands) = scripted(|k, _| match k {
        1 => Fault::Drop,
        2 => Fault::Garble,
        _ => Fault::Answer,
    });
    let mut robot = SerialRobot::connect(port, config()).unwrap();
    let s = robot.proximity().expect("the third attempt succeeds");
    assert!((s[4] - 600.0 / 1023.0).abs() < 1e-6);
    assert_eq!(robot.link_stats().failed_attempts, 2);
    assert_eq!(commands.lock().unwrap().as_slice(), ["B", "N", "N", "N"]);
}

#[test]
fn a_late_reply_never_answers_the_next_command() {
    // The first N's reply arrives after the timeout, while D is waiting for `d`.
    let (port, commands) = scripted(|k, _| {
        if k == 1 {
            Fault::Late(Duration::from_millis(45))
        } else {
            Fault::Answer
        }
    });
    let mut robot = SerialRobot::connect(port, config()).unwrap();
    robot.proximity().expect("the retry is answered");
    robot
        .set_speeds(WheelCommand::new(3, 4))
        .expect("D is answered by `d`, not by the stale `n`");
    std::thread::sleep(Duration::from_millis(30));
    assert_eq!(
        robot.position().expect("H after the stale reply landed"),
        [100, 100]
    );
    assert_eq!(commands.lock().unwrap()[..4], ["B", "N", "N", "D,3,4"]);
}

/// The error of the first proximity reading when every command after the version check
/// meets `fault`, and the commands sent.
fn proximity_error(fault: Fault) -> (RobotError, Commands) {
    let (port, commands) = scripted(move |k, _| if k == 0 { Fault::Answer } else { fault });
    let mut robot = SerialRobot::connect(port, config()).unwrap();
    (robot.proximity().unwrap_err(), commands)
}

#[test]
fn persistent_garbage_is_a_named_failure() {
    let (error, _) = proximity_error(Fault::Garble);
    assert_matches!(
        error,
        RobotError::Link {
            command: 'N',
            attempts: 3,
            last: LinkFault::Garbled(_)
        }
    );
    assert!(error.to_string().contains("garbled"), "{error}");
}

#[test]
fn a_closed_port_fails_at_once() {
    let (error, commands) = proximity_error(Fault::Close);
    assert_matches!(
        error,
        RobotError::Link {
            command: 'N',
            attempts: 1,
            last: LinkFault::Closed
        }
    );
    assert_eq!(commands.lock().unwrap().len(), 2);
}

fn run_loop(
    script: impl FnMut(usize, &str) -> Fault + Send + 'static,
    cycles: u64,
) -> (control::ControlReport, Commands) {
    let (port, commands) = scripted(script);
    let mut robot = SerialRobot::connect(port, config()).unwrap();
    let stop = AtomicBool::new(false);
    let report = drive(&mut robot, Braitenberg::default(), Some(cycles), &stop);
    (report, commands)
}

#[test]
fn the_loop_stops_the_motors_when_sensing_fails() {
    // Every N from the 10th command on is dropped; D still gets through.
    let (report, commands) = run_loop(
        |k, line| {
            if k >= 10 && line == "N" {
                Fault::Drop
            } else {
                Fault::Answer
            }
        },
        100,
    );
    assert_matches!(
        report.ending,
        Ending::Failed(RobotError::Link { command: 'N', .. })
    );
    assert!(report.stopped.is_ok());
    assert_eq!(last_speed_command(&commands).as_deref(), Some("D,0,0"));
    // What was gathered before the failure is kept.
    assert_eq!(report.timing.cycles, 4);
    assert_eq!(report.timing.latency.samples, 3);
    assert!(report.indicators.steps >= 2);
}

#[test]
fn the_loop_reports_a_port_closed_mid_run() {
    let (report, commands) = run_loop(
        |k, _| if k >= 12 { Fault::Close } else { Fault::Answer },
        100,
    );
    assert_matches!(
        report.ending,
        Ending::Failed(RobotError::Link {
            last: LinkFault::Closed,
            ..
        })
    );
    // The final D,0,0 cannot get through a closed port, and that is reported too.
    assert!(report.stopped.is_err());
    assert!(commands.lock().unwrap().len() <= 13);
}

#[test]
fn the_loop_rides_out_occasional_faults() {
    let (report, commands) = run_loop(
        |k, _| match k % 17 {
            5 => Fault::Drop,
            9 => Fault::Garble,
            13 => Fault::Late(Duration::from_millis(40)),
            _ => Fault::Answer,
        },
        40,
    );
    assert_matches!(report.ending, Ending::Completed);
    assert_eq!(report.timing.cycles, 40);
    // Each fault costs a timeout of 30 ms, six times the 5 ms period: overruns, counted.
    assert!(report.timing.overruns > 0);
    assert!(report.stopped.is_ok());
    assert_eq!(last_speed_command(&commands).as_deref(), Some("D,0,0"));
    // Something on the right: the vehicle avoided, every move an avoidance move.
    assert_eq!(report.indicators.avoidance_moves, 39);
}

#[test]
fn the_loop_stops_when_asked() {
    let (port, commands) = scripted(|_, _| Fault::Answer);
    let mut robot = SerialRobot::connect(port, config()).unwrap();
    let stop = AtomicBool::new(true);
    let report = drive(&mut robot, Braitenberg::default(), None, &stop);
    assert_matches!(report.ending, Ending::Interrupted);
    assert_eq!(report.timing.cycles, 0);
    assert_eq!(last_speed_command(&commands).as_deref(), Some("D,0,0"));
}

#[test]
fn an_interrupt_ends_the_wait_for_a_silent_robot_and_the_stop_is_still_tried() {
    let (port, commands) = scripted(|k, _| if k == 0 { Fault::Answer } else { Fault::Drop });
    let slow = SerialConfig {
        reply_timeout: Duration::from_secs(5),
        ..config()
    };
    let flag = Arc::new(AtomicBool::new(false));
    let mut robot = SerialRobot::connect_with_interrupt(port, slow, Arc::clone(&flag)).unwrap();
    let setter = Arc::clone(&flag);
    let started = Instant::now();
    std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(100));
        setter.store(true, std::sync::atomic::Ordering::SeqCst);
    });
    let sensed = robot.proximity();
    let waited = started.elapsed();
    assert_matches!(sensed, Err(RobotError::Interrupted { command: 'N' }));
    // Not the three 5 s attempts.
    assert!(waited < Duration::from_secs(2), "{waited:?}");
    // Still interrupted, the stop is sent, and tried for the stop budget only.
    let started = Instant::now();
    let stopped = robot.stop();
    let took = started.elapsed();
    assert!(stopped.is_err(), "nobody acknowledges");
    assert!(
        took >= khepera_robot::STOP_BUDGET && took < khepera_robot::STOP_BUDGET * 3,
        "{took:?}"
    );
    assert_eq!(last_speed_command(&commands).as_deref(), Some("D,0,0"));
    // An interrupt is not the link's fault: only the stop's attempts are counted against it.
    let stats = robot.link_stats();
    assert_eq!(stats.failed_attempts, stats.timeouts);
}

#[test]
fn a_reply_that_lost_its_line_ending_is_retried_after_the_idle_gap_not_the_timeout() {
    // The first proximity reply arrives without its line ending; the retry gets a whole one.
    let (port, _) = scripted(|k, _| {
        if k == 1 {
            Fault::Unended
        } else {
            Fault::Answer
        }
    });
    let slow = SerialConfig {
        reply_timeout: Duration::from_secs(5),
        ..config()
    };
    let mut robot = SerialRobot::connect(port, slow).unwrap();
    let started = Instant::now();
    robot.proximity().unwrap();
    let took = started.elapsed();
    assert!(took < Duration::from_secs(1), "{took:?}");
    let stats = robot.link_stats();
    assert_eq!((stats.garbled, stats.timeouts), (1, 0), "{stats:?}");
}
