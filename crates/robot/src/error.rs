//! Errors of the protocol, the link and the robots.

use std::time::Duration;

/// A reply (or, on the virtual robot's side, a command) that breaks the protocol.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    /// Nothing but the line ending.
    #[error("empty line")]
    Empty,
    /// Bytes that are not printable ASCII (line noise, a wrong baud rate).
    #[error("non-ASCII bytes in {0:?}")]
    NotAscii(String),
    /// A line longer than any reply of the protocol, without a line ending.
    #[error("line longer than {0} bytes without a line ending")]
    TooLong(usize),
    /// The reply does not start with the command's letter in lower case.
    #[error("expected a reply starting with `{expected}`, got {got:?}")]
    WrongEcho {
        /// The expected lower-case letter.
        expected: char,
        /// The whole reply.
        got: String,
    },
    /// The robot rejected the command (`z,Protocol error` or a "command not found" message).
    #[error("the robot rejected `{command}`: {reply:?}")]
    Rejected {
        /// The command's letter.
        command: char,
        /// The robot's reply.
        reply: String,
    },
    /// The reply or command has the wrong number of comma-separated values.
    #[error("`{letter}` takes {expected} values, got {got}")]
    FieldCount {
        /// The letter.
        letter: char,
        /// How many values the protocol defines.
        expected: usize,
        /// How many there were.
        got: usize,
    },
    /// A value is not a decimal number.
    #[error("value {index} of `{letter}` is not a number: {text:?}")]
    NotANumber {
        /// The letter.
        letter: char,
        /// The value's position, from 0.
        index: usize,
        /// The text.
        text: String,
    },
    /// A value is outside the range the protocol allows.
    #[error("value {index} of `{letter}` is {value}, outside {min}..={max}")]
    OutOfRange {
        /// The letter.
        letter: char,
        /// The value's position, from 0.
        index: usize,
        /// The value.
        value: i64,
        /// The smallest allowed value.
        min: i64,
        /// The largest allowed value.
        max: i64,
    },
    /// A command letter this implementation does not know.
    #[error("unknown command {0:?}")]
    UnknownCommand(String),
}

/// Why one attempt at a command failed.
#[derive(Debug, thiserror::Error)]
pub enum LinkFault {
    /// No complete reply within the timeout.
    #[error("no reply within {0:?}")]
    Timeout(Duration),
    /// A reply arrived but is not valid.
    #[error("garbled reply: {0}")]
    Garbled(#[from] ProtocolError),
    /// Part of a reply arrived, then the line went quiet without a line ending.
    #[error("incomplete reply {0:?} (no line ending)")]
    Incomplete(String),
    /// The wait was cut short by an interrupt (a signal), not by the link.
    #[error("interrupted")]
    Interrupted,
    /// The port was closed (end of file or hang-up).
    #[error("the port was closed")]
    Closed,
    /// The operating system reported an error on the port.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
}

/// Everything that can go wrong talking to a robot.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// Every attempt at a command failed: the link is down or the peer is not a Khepera.
    #[error("command `{command}` failed {attempts} times; last: {last}")]
    Link {
        /// The command's letter.
        command: char,
        /// How many times it was sent.
        attempts: u32,
        /// Why the last attempt failed.
        last: LinkFault,
    },
    /// A command was abandoned because the run was interrupted (a signal) while it waited.
    #[error("command `{command}` abandoned: interrupted")]
    Interrupted {
        /// The command's letter.
        command: char,
    },
    /// The serial port could not be opened or configured.
    #[error("cannot open serial port {path}: {source}")]
    Open {
        /// The device path.
        path: String,
        /// The driver's error.
        source: serialport::Error,
    },
    /// The robot sent readings outside [0, 1] after scaling (never from a valid `n` reply).
    #[error("invalid readings: {0}")]
    Readings(#[from] qlearn::InputError),
    /// The simulated robot could not be set up.
    #[error("simulator: {0}")]
    Sim(#[from] khepera_sim::ArenaError),
}
