//! Guards `--live` end to end with a real client of the Foxglove WebSocket protocol
//! (subprotocol `foxglove.sdk.v1`, the SDK's name for the published `foxglove.websocket.v1`,
//! with schemas inline in the advertisements: JSON `serverInfo` and `advertise`, a JSON
//! `subscribe`, binary `messageData` frames of opcode 1, subscription id, log time and the
//! message): `run --live` serves the run's poses, and a `control --live` run keeps its cycle
//! when its client stops reading and then vanishes mid-stream.

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, ChildStderr, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use khepera_record::read::{self, Recording};
use khepera_record::topics;
use serde_json::{Value, json};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

mod common;

use common::{KHEPERA, Server};

type Socket = WebSocket<MaybeTlsStream<TcpStream>>;

/// Kills the child on drop if still alive.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `khepera ARGS` and reads the live view's port from its stderr; the rest of stderr
/// comes through the returned receiver.
fn start(args: &[&str]) -> (Running, u16, mpsc::Receiver<String>) {
    let mut child = Command::new(KHEPERA)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("khepera starts");
    let stderr: ChildStderr = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let running = Running(child);
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        let line = rx
            .recv_timeout(left)
            .expect("the live view's address on stderr");
        if let Some(rest) = line.split("live view on ws://").nth(1) {
            let addr = rest.split_whitespace().next().unwrap();
            let port = addr.rsplit_once(':').unwrap().1.parse().unwrap();
            return (running, port, rx);
        }
    }
}

/// Connects as a Foxglove WebSocket client and returns the socket and the advertised channels
/// by topic (id and schema name).
fn connect(port: u16) -> (Socket, Vec<(String, u64, String)>) {
    let mut request = format!("ws://127.0.0.1:{port}")
        .into_client_request()
        .unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
    let (mut socket, response) = tungstenite::connect(request).expect("the server accepts");
    assert_eq!(
        response.headers()["Sec-WebSocket-Protocol"],
        "foxglove.sdk.v1"
    );
    let mut channels = Vec::new();
    let mut server_info = false;
    while channels.len() < topics::ALL.len() {
        let Message::Text(text) = socket.read().unwrap() else {
            continue;
        };
        let v: Value = serde_json::from_str(&text).unwrap();
        match v["op"].as_str() {
            Some("serverInfo") => server_info = true,
            Some("advertise") => {
                for c in v["channels"].as_array().unwrap() {
                    assert_eq!(c["encoding"], "protobuf", "{c}");
                    channels.push((
                        c["topic"].as_str().unwrap().to_owned(),
                        c["id"].as_u64().unwrap(),
                        c["schemaName"].as_str().unwrap().to_owned(),
                    ));
                }
            }
            _ => {}
        }
    }
    assert!(server_info, "serverInfo comes first");
    (socket, channels)
}

/// Subscribes to `topics` (subscription id k + 1 for the k-th).
fn subscribe(socket: &mut Socket, channels: &[(String, u64, String)], topics: &[&str]) {
    let subscriptions: Vec<Value> = topics
        .iter()
        .enumerate()
        .map(|(k, topic)| {
            let (_, id, _) = channels
                .iter()
                .find(|(t, ..)| t == topic)
                .unwrap_or_else(|| panic!("{topic} is not advertised"));
            json!({"id": k + 1, "channelId": id})
        })
        .collect();
    let op = json!({"op": "subscribe", "subscriptions": subscriptions});
    socket.send(Message::Text(op.to_string().into())).unwrap();
}

/// The next `messageData` frame: subscription id, log time, message.
fn message(socket: &mut Socket) -> (u32, u64, Vec<u8>) {
    loop {
        if let Message::Binary(b) = socket.read().unwrap() {
            assert_eq!(b[0], 1, "messageData opcode");
            let sub = u32::from_le_bytes(b[1..5].try_into().unwrap());
            let time = u64::from_le_bytes(b[5..13].try_into().unwrap());
            return (sub, time, b[13..].to_vec());
        }
    }
}

#[test]
fn run_live_serves_the_runs_poses() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let mcap_arg = mcap.to_str().unwrap();
    // At robot pace (200 ms a step) every step is sent: 30 steps, 6 s.
    let (mut run, port, _stderr) = start(&[
        "run",
        "--arena",
        "a4",
        "--seed",
        "3",
        "--steps",
        "30",
        "--json",
        "--mcap",
        mcap_arg,
        "--live",
        "127.0.0.1:0",
        "--realtime",
    ]);
    let (mut socket, channels) = connect(port);
    for (topic, schema) in topics::ALL {
        assert!(
            channels.iter().any(|(t, _, s)| t == topic && s == schema),
            "{topic} ({schema}) advertised: {channels:?}"
        );
    }
    subscribe(&mut socket, &channels, &[topics::POSE]);
    let mut received = Vec::new();
    while received.len() < 5 {
        let (sub, time, data) = message(&mut socket);
        assert_eq!(sub, 1);
        received.push((time, read::decode_pose(&data).unwrap()));
    }
    drop(socket);
    let status = run.0.wait().unwrap();
    assert!(status.success());
    // Each pose received is the run's pose at that robot time, as the recording holds it.
    // The live view places the robot at every step it sends; the file holds every step's pose.
    let poses = Recording::open(&mcap).unwrap().poses;
    assert_eq!(poses.len(), 31);
    for (time, pose) in &received {
        assert_eq!(time % 200_000_000, 0, "{time} ns is a step's end");
        let k = (time / 200_000_000) as usize;
        assert_eq!(*pose, poses[k], "the pose at {time} ns");
    }
    assert!(
        received.windows(2).all(|w| w[1].0 > w[0].0),
        "robot time goes on"
    );
}

#[test]
fn a_stuck_then_vanished_client_does_not_hold_up_the_control_loop() {
    let server = Server::start();
    let robot = format!("serial:{}", server.path);
    // 200 ms cycles for 4 s: 20 cycles.
    let (run, port, _stderr) = start(&[
        "control",
        "--robot",
        &robot,
        "--period-ms",
        "200",
        "--duration-s",
        "4",
        "--json",
        "--live",
        "127.0.0.1:0",
    ]);
    let started = Instant::now();
    // One client subscribes to everything and never reads again. (The run's few hundred
    // messages fit the sockets' buffers, so the SDK's own full-queue path, which drops the
    // oldest, is not reached here; what is tested is that a reader that stops or vanishes
    // costs the loop nothing.)
    let (mut stuck, channels) = connect(port);
    let all: Vec<&str> = topics::ALL.iter().map(|(t, _)| *t).collect();
    subscribe(&mut stuck, &channels, &all);
    // Another reads a few moves, then vanishes without a close frame, as a killed process.
    let (mut vanishing, channels) = connect(port);
    subscribe(&mut vanishing, &channels, &all);
    let mut moves = 0;
    while moves < 3 {
        let (sub, _, _) = message(&mut vanishing);
        if sub as usize == all.iter().position(|t| *t == topics::STEP).unwrap() + 1 {
            moves += 1;
        }
    }
    if let MaybeTlsStream::Plain(tcp) = vanishing.get_mut() {
        tcp.shutdown(std::net::Shutdown::Both).unwrap();
    }
    drop(vanishing);
    let out = {
        let mut run = run;
        let child = std::mem::replace(&mut run.0, Command::new("true").spawn().unwrap());
        child.wait_with_output().unwrap()
    };
    let took = started.elapsed();
    drop(stuck);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    // The run ended at its duration, not held by the stuck client.
    assert!(took < Duration::from_secs(8), "the run took {took:?}");
    // Every cycle woke within 20 ms of its deadline (a tenth of the period).
    let jitter = report["jitter_us"]["max"].as_f64().unwrap();
    assert!(jitter < 20_000.0, "jitter {jitter} µs: {report}");
    assert!(report["cycles"].as_u64().unwrap_or(0) >= 15, "{report}");
    server.finish();
}
