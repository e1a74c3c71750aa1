//! A scripted robot on a pseudo-terminal for the `control` tests: it answers in a dialect
//! (the Khepera's or the e-puck's), drops, garbles, corrupts or delays replies, or closes the
//! port, as a script says, and returns every command line it received.

use std::io::{Read, Write};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use khepera_robot::open_pty;

use super::KHEPERA;

#[path = "../../../robot/tests/common/script.rs"]
pub mod script;

pub use script::{Fault, Lines};

/// How a scripted robot answers well, and what it sends when it garbles.
#[derive(Clone, Copy)]
pub struct Dialect {
    /// The good answer to a command line, its line ending included.
    pub answer: fn(&str) -> String,
    /// A garbled reply.
    pub garbled: &'static [u8],
}

/// A Khepera whose front-right sensors see an obstacle: every move is the avoidance
/// module's.
pub const KHEPERA_DIALECT: Dialect = Dialect {
    answer: khepera_answer,
    garbled: b"N,\xff\xfe12,,7\r\n",
};

/// [`KHEPERA_DIALECT`]'s answer to a command line.
pub fn khepera_answer(line: &str) -> String {
    match line.as_bytes().first() {
        Some(b'B') => "b,5.02,5.01\r\n".into(),
        Some(b'N') => "n,0,0,0,0,600,300,0,0\r\n".into(),
        Some(b'H') => "h,0,0\r\n".into(),
        Some(b'D') => "d\r\n".into(),
        _ => "z,Protocol error\r\n".into(),
    }
}

/// The script of a robot whose sensing fails after command 30: every `N` from then on meets
/// `fault`, every other command is answered.
pub fn sensing_fails_after_30(k: usize, line: &str, fault: Fault) -> Fault {
    if k > 30 && line == "N" {
        fault
    } else {
        Fault::Answer
    }
}

/// Serves a pseudo-terminal as a robot whose good answer to a command line is `dialect.answer`,
/// with `script(k, line)` deciding the fate of the k-th command; returns the pty's path and
/// the thread that returns the commands received once `stop` is set (or the port closed).
pub fn peer(
    dialect: Dialect,
    script: fn(usize, &str) -> Fault,
    stop: Arc<AtomicBool>,
) -> (String, JoinHandle<Vec<String>>) {
    let (mut served, client, path) = open_pty().expect("a pseudo-terminal");
    let handle = std::thread::spawn(move || {
        let mut client = Some(client);
        let commands = Arc::new(Mutex::new(Vec::new()));
        let mut lines = Lines::default();
        let mut buf = [0u8; 256];
        while !stop.load(Ordering::SeqCst) {
            let n = match served.read(&mut buf) {
                Ok(n) => n,
                Err(_) => continue,
            };
            for text in lines.complete(&buf[..n]) {
                let k = {
                    let mut c = commands.lock().unwrap();
                    c.push(text.clone());
                    c.len() - 1
                };
                match script(k, &text) {
                    Fault::Answer => served
                        .write_all((dialect.answer)(&text).as_bytes())
                        .unwrap(),
                    Fault::Drop => {}
                    Fault::Garble => served.write_all(dialect.garbled).unwrap(),
                    Fault::Corrupt => served
                        .write_all(&script::corrupt((dialect.answer)(&text), k))
                        .unwrap(),
                    Fault::Unended => served
                        .write_all((dialect.answer)(&text).trim_end_matches("\r\n").as_bytes())
                        .unwrap(),
                    Fault::Late(d) => {
                        std::thread::sleep(d);
                        served
                            .write_all((dialect.answer)(&text).as_bytes())
                            .unwrap();
                    }
                    Fault::Close => {
                        // Both ends of the terminal go: the controller's side hangs up.
                        drop(client.take());
                        drop(served);
                        return commands.lock().unwrap().clone();
                    }
                }
            }
        }
        drop(client);
        commands.lock().unwrap().clone()
    });
    (path, handle)
}

/// One controller and its peer at a time: the faults are defined against a short reply
/// timeout, and six controllers and peers at once on a loaded 2-core machine can miss that
/// deadline with no fault at all.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Runs `khepera control --robot ROBOT --json ARGS` against a scripted peer answering in
/// `dialect` as `script` says, `robot(path)` naming the robot on the peer's pty; returns the
/// controller's output and the commands the peer received. Neither may panic.
pub fn control_against(
    dialect: Dialect,
    script: fn(usize, &str) -> Fault,
    robot: impl Fn(&str) -> String,
    args: &[&str],
) -> (Output, Vec<String>) {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let stop = Arc::new(AtomicBool::new(false));
    let (path, handle) = peer(dialect, script, Arc::clone(&stop));
    let out = Command::new(KHEPERA)
        .args(["control", "--robot", &robot(&path), "--json"])
        .args(args)
        .output()
        .expect("khepera control runs");
    stop.store(true, Ordering::SeqCst);
    let commands = handle.join().expect("the peer never panics");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out, commands)
}

/// Checks that a controller's run failed (exit status 1) saying the motors were stopped, and
/// that the stop was the last speed command the peer received; the controller's stderr.
pub fn failed_with_the_stop(out: &Output, commands: &[String]) -> String {
    let stderr = super::exited(out, 1);
    assert!(stderr.contains("motors stopped"), "{stderr}");
    assert_eq!(last_speed(commands), Some("D,0,0"));
    stderr
}

/// The last speed command the peer received.
pub fn last_speed(commands: &[String]) -> Option<&str> {
    commands
        .iter()
        .rev()
        .find(|c| c.starts_with('D'))
        .map(String::as_str)
}
