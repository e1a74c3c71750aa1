//! A scripted in-process serial peer for the link tests (`serial_faults.rs` for the Khepera,
//! `epuck_link.rs` for the e-puck): it drops, garbles, delays or cuts its replies as a script
//! says, and records every command line it receives.

use std::collections::VecDeque;
use std::io::{self, Read, Write};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use khepera_robot::control::{self, Avoider, ControlConfig, ControlReport};
use khepera_robot::{Link, LinkFault, Robot, RobotError, SerialConfig};
use qlearn::Braitenberg;

mod script;

pub use script::Fault;
use script::{Lines, corrupt};

/// The robot the scripted peer plays, with fixed readings.
#[allow(dead_code)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Peer {
    Khepera,
    Epuck,
}

impl Peer {
    /// The good answer to a command line, without its line ending.
    fn answer(self, line: &str) -> String {
        let reply = match (self, line.as_bytes().first()) {
            (Self::Khepera, Some(b'B')) => "b,5.02,5.01",
            // Something on the front right: the Braitenberg vehicle turns.
            (Self::Khepera, Some(b'N')) => "n,0,0,0,0,600,300,0,0",
            (Self::Khepera, Some(b'H')) => "h,100,100",
            (Self::Epuck, Some(b'V')) => "v,Version 1.2.2 August 2010 GCtronic",
            // Something on the front right (ps0, ps1): the Braitenberg vehicle turns.
            (Self::Epuck, Some(b'N')) => "n,300,150,0,0,0,0,0,0",
            (Self::Epuck, Some(b'Q')) => "q,100,100",
            (_, Some(b'D')) => "d",
            _ => "z,Protocol error",
        };
        reply.into()
    }
}

/// The command lines the peer received, in order.
pub type Commands = Arc<Mutex<Vec<String>>>;

/// Asserts that `value` matches `pattern`, showing it if not.
macro_rules! assert_matches {
    ($value:expr, $pattern:pat $(if $guard:expr)?) => {{
        let value = &$value;
        assert!(matches!(value, $pattern $(if $guard)?), "{value:?}");
    }};
}

/// Decides the fate of the k-th command.
pub type Script = Box<dyn FnMut(usize, &str) -> Fault + Send>;

/// The peer: a robot with fixed readings whose answer to a command line, when it answers
/// well, is `peer`'s, and whose fate for the k-th command (0-based) is
/// decided by `script(k, command_line)`.
pub struct ScriptedPort {
    peer: Peer,
    script: Script,
    received: Lines,
    /// Bytes on the wire with the time they arrive.
    outgoing: VecDeque<(Instant, u8)>,
    commands: Arc<Mutex<Vec<String>>>,
    closed: bool,
}

impl ScriptedPort {
    /// A port answering as `peer`, and the command lines it receives.
    pub fn new(
        peer: Peer,
        script: impl FnMut(usize, &str) -> Fault + Send + 'static,
    ) -> (Self, Commands) {
        let commands = Arc::new(Mutex::new(Vec::new()));
        let port = Self {
            peer,
            script: Box::new(script),
            received: Lines::default(),
            outgoing: VecDeque::new(),
            commands: Arc::clone(&commands),
            closed: false,
        };
        (port, commands)
    }

    fn on_line(&mut self, line: String) {
        let k = {
            let mut c = self.commands.lock().unwrap();
            c.push(line.clone());
            c.len() - 1
        };
        let at = |delay: Duration, text: &str| {
            text.bytes()
                .map(move |b| (Instant::now() + delay, b))
                .collect::<Vec<_>>()
        };
        match (self.script)(k, &line) {
            Fault::Answer => self
                .outgoing
                .extend(at(Duration::ZERO, &(self.peer.answer(&line) + "\r\n"))),
            Fault::Drop => {}
            Fault::Garble => {
                let mut reply = self.peer.answer(&line).into_bytes();
                // A flipped bit in the echo letter and noise in the values.
                reply[0] ^= 0x20;
                reply.extend_from_slice(b",\xff7\r\n");
                let now = Instant::now();
                self.outgoing.extend(reply.into_iter().map(|b| (now, b)));
            }
            Fault::Late(d) => self
                .outgoing
                .extend(at(d, &(self.peer.answer(&line) + "\r\n"))),
            Fault::Close => self.closed = true,
            Fault::Unended => self
                .outgoing
                .extend(at(Duration::ZERO, &self.peer.answer(&line))),
            Fault::Corrupt => {
                let now = Instant::now();
                let reply = corrupt(self.peer.answer(&line) + "\r\n", k);
                self.outgoing.extend(reply.into_iter().map(|b| (now, b)));
            }
        }
    }
}

impl Read for ScriptedPort {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.closed {
            return Ok(0);
        }
        let now = Instant::now();
        let mut n = 0;
        while n < buf.len() {
            match self.outgoing.front() {
                Some(&(t, b)) if t <= now => {
                    buf[n] = b;
                    n += 1;
                    self.outgoing.pop_front();
                }
                _ => break,
            }
        }
        if n == 0 {
            // A serial port's read timeout, shortened.
            std::thread::sleep(Duration::from_millis(1));
            return Err(io::ErrorKind::TimedOut.into());
        }
        Ok(n)
    }
}

impl Write for ScriptedPort {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.closed {
            return Err(io::ErrorKind::BrokenPipe.into());
        }
        for line in self.received.complete(buf) {
            self.on_line(line);
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Link for ScriptedPort {
    fn discard_input(&mut self) -> io::Result<()> {
        // Only what has arrived can be flushed; bytes still on the wire arrive later.
        let now = Instant::now();
        self.outgoing.retain(|&(t, _)| t > now);
        Ok(())
    }
}

/// A short reply timeout, three attempts: the faults are seen quickly.
pub fn config() -> SerialConfig {
    SerialConfig {
        reply_timeout: Duration::from_millis(30),
        attempts: 3,
        idle_gap: khepera_robot::MIN_IDLE_GAP,
    }
}

/// Drives `robot` with `braitenberg` every 5 ms for `cycles` control cycles (without end if
/// `None`) or until `stop` is set.
#[allow(dead_code)]
pub fn drive(
    robot: &mut dyn Robot,
    mut braitenberg: Braitenberg,
    cycles: Option<u64>,
    stop: &AtomicBool,
) -> ControlReport {
    let config = ControlConfig::new(Duration::from_millis(5), cycles);
    control::run(
        robot,
        &mut Avoider::Fixed(&mut braitenberg),
        &config,
        stop,
        &mut (),
    )
}

/// Connecting to `peer` gone silent gives up after three timed-out attempts at its version
/// command `version`, sent three times.
#[allow(dead_code)]
pub fn silence_refuses_the_connection<R>(
    peer: Peer,
    connect: impl FnOnce(ScriptedPort) -> Result<R, RobotError>,
    version: char,
) {
    let (port, commands) = ScriptedPort::new(peer, |_, _| Fault::Drop);
    let error = connect(port).err().expect("no robot");
    assert_matches!(
        error,
        RobotError::Link {
            command,
            attempts: 3,
            last: LinkFault::Timeout(_)
        } if *command == version
    );
    assert_eq!(commands.lock().unwrap().len(), 3);
}
