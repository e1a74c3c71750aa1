//! A Khepera over a serial link: commands sent, replies validated, failures retried.

use std::io;
use std::time::{Duration, Instant};

use qlearn::{Situation, WheelCommand, check_situation};
use serialport::{DataBits, FlowControl, Parity, StopBits, TTYPort};

use crate::error::{LinkFault, RobotError};
use crate::link::{Link, is_timeout};
use crate::protocol::{Command, MAX_LINE, Reply, Version, reading_to_unit};
use crate::robot::Robot;

/// The baud rates the robot's jumpers offer.
pub const BAUD_RATES: [u32; 5] = [9600, 19200, 38400, 57600, 115200];

/// How the serial robot talks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SerialConfig {
    /// How long one attempt waits for a complete reply. Drivers of the robot use 0.3-0.5 s.
    pub reply_timeout: Duration,
    /// Attempts per command before the link is declared failed (drivers use 3).
    pub attempts: u32,
}

impl Default for SerialConfig {
    fn default() -> Self {
        Self {
            reply_timeout: Duration::from_millis(300),
            attempts: 3,
        }
    }
}

/// Counts of what happened on the link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LinkStats {
    /// Commands that got a valid reply.
    pub completed: u64,
    /// Attempts that failed and were retried or given up.
    pub failed_attempts: u64,
}

/// A Khepera over `L`.
pub struct SerialRobot<L: Link> {
    link: L,
    config: SerialConfig,
    pending: Vec<u8>,
    version: Version,
    stats: LinkStats,
}

/// Opens `path` as the robot's link: `baud` (one of [`BAUD_RATES`]), 8 data bits, no parity,
/// 2 stop bits, no flow control.
pub fn open_port(path: &str, baud: u32, timeout: Duration) -> Result<TTYPort, RobotError> {
    serialport::new(path, baud)
        .data_bits(DataBits::Eight)
        .parity(Parity::None)
        .stop_bits(StopBits::Two)
        .flow_control(FlowControl::None)
        .timeout(timeout)
        .open_native()
        .map_err(|source| RobotError::Open {
            path: path.to_owned(),
            source: not_a_port(path, source),
        })
}

/// `source`, or a clearer error when `path` is not a serial port at all: a regular file, a
/// directory, or a device that is not a terminal (`/dev/null`), which the driver reports as
/// the bare `ENOTTY` ("Not a typewriter").
fn not_a_port(path: &str, source: serialport::Error) -> serialport::Error {
    use std::os::unix::fs::FileTypeExt;
    let what = match std::fs::metadata(path) {
        Ok(m) if m.is_file() => "a regular file",
        Ok(m) if m.is_dir() => "a directory",
        Ok(m) if m.file_type().is_fifo() => "a FIFO",
        Ok(m) if m.file_type().is_socket() => "a socket",
        Ok(_) if source.description == nix::errno::Errno::ENOTTY.desc() => {
            "a device that is not a terminal"
        }
        _ => return source,
    };
    serialport::Error::new(
        serialport::ErrorKind::NoDevice,
        format!("not a serial port: {path} is {what} (give the robot's tty, e.g. /dev/ttyUSB0)"),
    )
}

impl<L: Link> SerialRobot<L> {
    /// Connects over `link`: asks for the version (`B`) and checks the reply, which proves a
    /// Khepera (real or virtual) is answering at this baud rate.
    pub fn connect(link: L, config: SerialConfig) -> Result<Self, RobotError> {
        let mut robot = Self {
            link,
            config: SerialConfig {
                attempts: config.attempts.max(1),
                ..config
            },
            pending: Vec::with_capacity(MAX_LINE),
            version: Version {
                bios: String::new(),
                protocol: String::new(),
            },
            stats: LinkStats::default(),
        };
        match robot.transact(&Command::Version)? {
            Reply::Version(v) => robot.version = v,
            // `Reply::parse` only returns the reply matching the command.
            other => unreachable!("a version reply, got {other:?}"),
        }
        Ok(robot)
    }

    /// The version the robot reported at connection.
    pub fn version(&self) -> &Version {
        &self.version
    }

    /// What happened on the link so far.
    pub fn link_stats(&self) -> LinkStats {
        self.stats
    }

    /// The link, for tests and for closing it.
    pub fn into_link(self) -> L {
        self.link
    }

    /// Sends `command` and returns its validated reply. On a timeout, a garbled reply or an
    /// i/o error the input is flushed and the command sent again, up to the configured number
    /// of attempts.
    pub fn transact(&mut self, command: &Command) -> Result<Reply, RobotError> {
        let bytes = command.encode();
        let mut last = LinkFault::Timeout(self.config.reply_timeout);
        for attempt in 1..=self.config.attempts {
            // Flushing before every command, not only on a retry, keeps a reply that arrived
            // after its attempt timed out from answering the next command.
            self.flush_input();
            match self.attempt(command, bytes.as_bytes()) {
                Ok(reply) => {
                    self.stats.completed += 1;
                    return Ok(reply);
                }
                Err(fault) => {
                    self.stats.failed_attempts += 1;
                    let closed = matches!(fault, LinkFault::Closed);
                    last = fault;
                    if closed {
                        // A closed port stays closed: retrying only delays the report.
                        return Err(RobotError::Link {
                            command: command.letter(),
                            attempts: attempt,
                            last,
                        });
                    }
                }
            }
        }
        Err(RobotError::Link {
            command: command.letter(),
            attempts: self.config.attempts,
            last,
        })
    }

    fn attempt(&mut self, command: &Command, bytes: &[u8]) -> Result<Reply, LinkFault> {
        self.link.write_all(bytes).map_err(fault_of)?;
        self.link.flush().map_err(fault_of)?;
        let line = self.read_line()?;
        Ok(Reply::parse(command, &line)?)
    }

    fn flush_input(&mut self) {
        self.pending.clear();
        // Best effort: if the port cannot flush, validation still catches a stale reply.
        let _ = self.link.discard_input();
    }

    /// Reads one line, ended by LF, within the reply timeout. Blank lines are skipped.
    fn read_line(&mut self) -> Result<String, LinkFault> {
        let deadline = Instant::now() + self.config.reply_timeout;
        let mut chunk = [0u8; 64];
        loop {
            if let Some(end) = self.pending.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.pending.drain(..=end).collect();
                let text = String::from_utf8_lossy(&line)
                    .trim_end_matches(['\r', '\n'])
                    .to_owned();
                if text.is_empty() {
                    continue;
                }
                return Ok(text);
            }
            if self.pending.len() > MAX_LINE {
                self.pending.clear();
                return Err(crate::error::ProtocolError::TooLong(MAX_LINE).into());
            }
            if Instant::now() >= deadline {
                return Err(LinkFault::Timeout(self.config.reply_timeout));
            }
            match self.link.read(&mut chunk) {
                Ok(0) => return Err(LinkFault::Closed),
                Ok(n) => self.pending.extend_from_slice(&chunk[..n]),
                Err(e) if is_timeout(&e) => {}
                Err(e) => return Err(fault_of(e)),
            }
        }
    }
}

fn fault_of(e: io::Error) -> LinkFault {
    match e.kind() {
        io::ErrorKind::BrokenPipe
        | io::ErrorKind::UnexpectedEof
        | io::ErrorKind::ConnectionReset => LinkFault::Closed,
        // A pseudo-terminal whose other side closed answers EIO.
        _ if e.raw_os_error() == Some(5) => LinkFault::Closed,
        _ if is_timeout(&e) => LinkFault::Timeout(Duration::ZERO),
        _ => LinkFault::Io(e),
    }
}

impl<L: Link> Robot for SerialRobot<L> {
    fn proximity(&mut self) -> Result<Situation, RobotError> {
        match self.transact(&Command::ReadProximity)? {
            Reply::Proximity(raw) => {
                let situation = raw.map(reading_to_unit);
                check_situation(&situation)?;
                Ok(situation)
            }
            other => unreachable!("a proximity reply, got {other:?}"),
        }
    }

    fn set_speeds(&mut self, command: WheelCommand) -> Result<(), RobotError> {
        self.transact(&Command::set_speeds(command)).map(drop)
    }

    fn position(&mut self) -> Result<[i32; 2], RobotError> {
        match self.transact(&Command::ReadPosition)? {
            Reply::Position(p) => Ok(p),
            other => unreachable!("a position reply, got {other:?}"),
        }
    }
}
