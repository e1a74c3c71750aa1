//! Guards `khepera control` on a faulty serial link: a scripted peer on a pseudo-terminal
//! drops, garbles or delays replies, or closes the port mid-run. The controller must never
//! panic, must leave the motors stopped (`D,0,0` last when the link allows), and must report
//! what happened: its statistics, a clear message and a non-zero exit.

use std::io::{Read, Write};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use khepera_robot::open_pty;

const KHEPERA: &str = env!("CARGO_BIN_EXE_khepera");

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fault {
    Answer,
    Drop,
    Garble,
    Late(Duration),
    Close,
}

fn answer(line: &str) -> String {
    match line.as_bytes().first() {
        Some(b'B') => "b,5.02,5.01\r\n".into(),
        Some(b'N') => "n,0,0,0,0,600,300,0,0\r\n".into(),
        Some(b'H') => "h,0,0\r\n".into(),
        Some(b'D') => "d\r\n".into(),
        _ => "z,Protocol error\r\n".into(),
    }
}

/// Serves the pty with `script(k, line)` deciding the fate of the k-th command; returns the
/// commands received.
fn peer(
    script: fn(usize, &str) -> Fault,
    stop: Arc<AtomicBool>,
) -> (String, JoinHandle<Vec<String>>) {
    let (mut served, client, path) = open_pty().expect("a pseudo-terminal");
    let handle = std::thread::spawn(move || {
        let mut client = Some(client);
        let commands = Arc::new(Mutex::new(Vec::new()));
        let mut line = Vec::new();
        let mut buf = [0u8; 256];
        while !stop.load(Ordering::SeqCst) {
            let n = match served.read(&mut buf) {
                Ok(n) => n,
                Err(_) => continue,
            };
            for &b in &buf[..n] {
                if b != b'\n' && b != b'\r' {
                    line.push(b);
                    continue;
                }
                if line.is_empty() {
                    continue;
                }
                let text = String::from_utf8_lossy(&line).into_owned();
                line.clear();
                let k = {
                    let mut c = commands.lock().unwrap();
                    c.push(text.clone());
                    c.len() - 1
                };
                match script(k, &text) {
                    Fault::Answer => served.write_all(answer(&text).as_bytes()).unwrap(),
                    Fault::Drop => {}
                    Fault::Garble => served.write_all(b"N,\xff\xfe12,,7\r\n").unwrap(),
                    Fault::Late(d) => {
                        std::thread::sleep(d);
                        served.write_all(answer(&text).as_bytes()).unwrap();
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

fn run(script: fn(usize, &str) -> Fault, duration_s: &str) -> (Output, Vec<String>) {
    let stop = Arc::new(AtomicBool::new(false));
    let (path, handle) = peer(script, Arc::clone(&stop));
    let robot = format!("serial:{path}@38400");
    let out = Command::new(KHEPERA)
        .args([
            "control",
            "--robot",
            &robot,
            "--period-ms",
            "20",
            "--reply-timeout-ms",
            "50",
            "--json",
        ])
        .args(["--duration-s", duration_s])
        .output()
        .expect("khepera control runs");
    stop.store(true, Ordering::SeqCst);
    let commands = handle.join().expect("the peer never panics");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out, commands)
}

fn last_speed(commands: &[String]) -> Option<&str> {
    commands
        .iter()
        .rev()
        .find(|c| c.starts_with('D'))
        .map(String::as_str)
}

fn report(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

#[test]
fn dropped_sensor_replies_stop_the_robot_and_fail_clearly() {
    let (out, commands) = run(
        |k, line| {
            if k > 30 && line == "N" {
                Fault::Drop
            } else {
                Fault::Answer
            }
        },
        "5",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("robot failed after 11 cycles"), "{stderr}");
    assert!(
        stderr.contains("command `N` failed 3 times") && stderr.contains("no reply within 50ms"),
        "{stderr}"
    );
    assert!(stderr.contains("motors stopped"), "{stderr}");
    let r = report(&out);
    assert_eq!(r["ending"], "failed");
    assert_eq!(r["cycles"], 11);
    assert_eq!(r["indicators"]["steps"], 9);
    assert_eq!(last_speed(&commands), Some("D,0,0"));
}

#[test]
fn garbled_sensor_replies_stop_the_robot_and_fail_clearly() {
    let (out, commands) = run(
        |k, line| {
            if k > 30 && line == "N" {
                Fault::Garble
            } else {
                Fault::Answer
            }
        },
        "5",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("garbled reply"), "{stderr}");
    assert!(stderr.contains("motors stopped"), "{stderr}");
    assert_eq!(
        report(&out)["error"]
            .as_str()
            .map(|e| e.contains("garbled")),
        Some(true)
    );
    assert_eq!(last_speed(&commands), Some("D,0,0"));
}

#[test]
fn a_port_closed_mid_run_is_reported_without_a_panic() {
    let (out, commands) = run(
        |k, _| if k == 40 { Fault::Close } else { Fault::Answer },
        "5",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("the port was closed"), "{stderr}");
    assert!(
        stderr.contains("the motors could not be stopped"),
        "{stderr}"
    );
    let r = report(&out);
    assert_eq!(r["ending"], "failed");
    assert_eq!(r["motors_stopped"], false);
    assert_eq!(commands.len(), 41);
}

#[test]
fn occasional_late_or_lost_replies_are_retried_and_counted() {
    let (out, commands) = run(
        |k, _| match k % 23 {
            7 => Fault::Drop,
            15 => Fault::Late(Duration::from_millis(80)),
            _ => Fault::Answer,
        },
        "1",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let r = report(&out);
    assert_eq!(r["ending"], "completed");
    assert_eq!(r["cycles"], 50);
    assert!(r["link"]["failed_attempts"].as_u64().unwrap() >= 4, "{r}");
    assert!(r["overruns"].as_u64().unwrap() >= 1, "{r}");
    assert_eq!(last_speed(&commands), Some("D,0,0"));
}
