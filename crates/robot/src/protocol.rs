//! The Khepera I ASCII protocol: the commands this project uses, their replies, formatting and
//! validated parsing on both sides of the link.
//!
//! A command is an upper-case letter and comma-separated decimal integers ended by CR, LF or
//! CR LF; the reply starts with the same letter in lower case and ends with CR LF. Both sides
//! validate everything: the letter, the number of values and each value's range, so that line
//! noise or a wrong baud rate is caught as an error and never reaches a controller as data.

use qlearn::WheelCommand;

use crate::error::ProtocolError;

/// The largest wheel speed the robot takes, in pulses per 10 ms (both signs).
pub const MAX_SPEED: i16 = 127;
/// The largest proximity reading (10-bit A/D).
pub const MAX_READING: u16 = 1023;
/// No reply of the protocol is longer than this (`n` with eight 4-digit values is 42 bytes).
pub const MAX_LINE: usize = 128;
/// The reply of the virtual robot to an unknown letter, after the real robot's message.
pub const COMMAND_NOT_FOUND: &str = "z,Command not found";
/// The reply of the virtual robot to a wrong argument count or value, as simulators answer.
pub const PROTOCOL_ERROR: &str = "z,Protocol error";

/// What `L` does to a LED.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LedAction {
    /// 0: off.
    Off,
    /// 1: on.
    On,
    /// 2: toggle.
    Toggle,
}

/// The commands of the protocol this project sends (and the virtual robot answers).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// `B`: the software version, checked at connection.
    Version,
    /// `D,left,right`: wheel speeds in pulses per 10 ms, clamped to ±[`MAX_SPEED`].
    SetSpeeds(WheelCommand),
    /// `G,left,right`: set the position counters (pulses).
    SetPosition([i32; 2]),
    /// `H`: read the position counters.
    ReadPosition,
    /// `K`: the motion controller's status.
    Status,
    /// `L,n,action`: a LED (0 or 1).
    Led {
        /// The LED, 0 or 1.
        led: u8,
        /// What to do with it.
        action: LedAction,
    },
    /// `N`: the eight proximity readings.
    ReadProximity,
}

impl Command {
    /// `D` with both speeds clamped to the robot's range: a controller's output is never sent
    /// out of range.
    pub fn set_speeds(command: WheelCommand) -> Self {
        Self::SetSpeeds(command.clamped(MAX_SPEED))
    }

    /// The command's letter.
    pub fn letter(&self) -> char {
        match self {
            Self::Version => 'B',
            Self::SetSpeeds(_) => 'D',
            Self::SetPosition(_) => 'G',
            Self::ReadPosition => 'H',
            Self::Status => 'K',
            Self::Led { .. } => 'L',
            Self::ReadProximity => 'N',
        }
    }

    /// The command as sent on the link, ended by LF.
    pub fn encode(&self) -> String {
        match *self {
            Self::SetSpeeds(c) => {
                let c = c.clamped(MAX_SPEED);
                format!("D,{},{}\n", c.left, c.right)
            }
            Self::SetPosition([l, r]) => format!("G,{l},{r}\n"),
            Self::Led { led, action } => {
                let a = match action {
                    LedAction::Off => 0,
                    LedAction::On => 1,
                    LedAction::Toggle => 2,
                };
                format!("L,{led},{a}\n")
            }
            _ => format!("{}\n", self.letter()),
        }
    }

    /// Parses a command line as the robot does (the virtual robot's side). The line ending, if
    /// any, is ignored.
    pub fn parse(line: &str) -> Result<Self, ProtocolError> {
        let line = trim_line(line)?;
        let mut fields = line.split(',');
        let head = fields.next().unwrap_or_default();
        let values: Vec<&str> = fields.collect();
        let letter = match head.as_bytes() {
            [b] if b.is_ascii_uppercase() => char::from(*b),
            _ => return Err(ProtocolError::UnknownCommand(head.to_owned())),
        };
        let n = |expected: usize| count(letter, &values, expected);
        match letter {
            'B' => n(0).map(|()| Self::Version),
            'H' => n(0).map(|()| Self::ReadPosition),
            'K' => n(0).map(|()| Self::Status),
            'N' => n(0).map(|()| Self::ReadProximity),
            'D' => {
                n(2)?;
                // The robot's motor controller saturates; so does the virtual robot's.
                let l = number(letter, 0, values[0], i32::MIN.into(), i32::MAX.into())?;
                let r = number(letter, 1, values[1], i32::MIN.into(), i32::MAX.into())?;
                let clamp = |v: i64| v.clamp(-i64::from(MAX_SPEED), i64::from(MAX_SPEED)) as i16;
                Ok(Self::SetSpeeds(WheelCommand::new(clamp(l), clamp(r))))
            }
            'G' => {
                n(2)?;
                let l = number(letter, 0, values[0], i32::MIN.into(), i32::MAX.into())?;
                let r = number(letter, 1, values[1], i32::MIN.into(), i32::MAX.into())?;
                Ok(Self::SetPosition([l as i32, r as i32]))
            }
            'L' => {
                n(2)?;
                let led = number(letter, 0, values[0], 0, 1)? as u8;
                let action = match number(letter, 1, values[1], 0, 2)? {
                    0 => LedAction::Off,
                    1 => LedAction::On,
                    _ => LedAction::Toggle,
                };
                Ok(Self::Led { led, action })
            }
            _ => Err(ProtocolError::UnknownCommand(head.to_owned())),
        }
    }
}

/// The robot's software version, the reply to `B`, e.g. `b,5.02,5.01`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Version {
    /// The BIOS version, e.g. "5.02".
    pub bios: String,
    /// The protocol version, e.g. "5.01".
    pub protocol: String,
}

/// A validated reply.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Reply {
    /// `b,bios,protocol`.
    Version(Version),
    /// `d`.
    SpeedsSet,
    /// `g`.
    PositionSet,
    /// `h,left,right`: the position counters, pulses.
    Position([i32; 2]),
    /// `k,lT,lM,lE,rT,rM,rE`: per wheel, on target, control mode and error.
    Status([i32; 6]),
    /// `l`.
    LedSet,
    /// `n,v0,...,v7`: proximity readings, 0..=1023.
    Proximity([u16; 8]),
}

impl Reply {
    /// Parses and validates the reply to `command`. The line ending, if any, is ignored.
    pub fn parse(command: &Command, line: &str) -> Result<Self, ProtocolError> {
        let line = trim_line(line)?;
        let expected = command.letter().to_ascii_lowercase();
        let mut fields = line.split(',');
        let head = fields.next().unwrap_or_default();
        if head != expected.to_string() {
            // Both `z,Protocol error` and the ROM's "command not found" text say the robot
            // understood the bytes and refused them: no retry can help, but it is still a
            // failed attempt, reported as such.
            if head == "z" || line.to_ascii_lowercase().contains("not found") {
                return Err(ProtocolError::Rejected {
                    command: command.letter(),
                    reply: line.to_owned(),
                });
            }
            return Err(ProtocolError::WrongEcho {
                expected,
                got: line.to_owned(),
            });
        }
        let values: Vec<&str> = fields.collect();
        let n = |k: usize| count(expected, &values, k);
        match command {
            Command::Version => {
                n(2)?;
                let version = |i: usize| -> Result<String, ProtocolError> {
                    let t = values[i];
                    let ok = !t.is_empty()
                        && t.split('.').count() <= 2
                        && t.split('.')
                            .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
                    if ok {
                        Ok(t.to_owned())
                    } else {
                        Err(ProtocolError::NotANumber {
                            letter: expected,
                            index: i,
                            text: t.to_owned(),
                        })
                    }
                };
                Ok(Self::Version(Version {
                    bios: version(0)?,
                    protocol: version(1)?,
                }))
            }
            Command::SetSpeeds(_) => n(0).map(|()| Self::SpeedsSet),
            Command::SetPosition(_) => n(0).map(|()| Self::PositionSet),
            Command::Led { .. } => n(0).map(|()| Self::LedSet),
            Command::ReadPosition => {
                n(2)?;
                let mut p = [0i32; 2];
                for (i, v) in p.iter_mut().enumerate() {
                    *v = number(expected, i, values[i], i32::MIN.into(), i32::MAX.into())? as i32;
                }
                Ok(Self::Position(p))
            }
            Command::Status => {
                n(6)?;
                let mut s = [0i32; 6];
                for (i, v) in s.iter_mut().enumerate() {
                    *v = number(expected, i, values[i], i32::MIN.into(), i32::MAX.into())? as i32;
                }
                Ok(Self::Status(s))
            }
            Command::ReadProximity => {
                n(8)?;
                let mut r = [0u16; 8];
                for (i, v) in r.iter_mut().enumerate() {
                    *v = number(expected, i, values[i], 0, MAX_READING.into())? as u16;
                }
                Ok(Self::Proximity(r))
            }
        }
    }

    /// The reply as the robot sends it, ended by CR LF.
    pub fn encode(&self) -> String {
        let body = match self {
            Self::Version(v) => format!("b,{},{}", v.bios, v.protocol),
            Self::SpeedsSet => "d".to_owned(),
            Self::PositionSet => "g".to_owned(),
            Self::LedSet => "l".to_owned(),
            Self::Position([l, r]) => format!("h,{l},{r}"),
            Self::Status(s) => format!("k,{},{},{},{},{},{}", s[0], s[1], s[2], s[3], s[4], s[5]),
            Self::Proximity(r) => {
                let mut s = String::with_capacity(44);
                s.push('n');
                for v in r {
                    s.push(',');
                    s.push_str(&v.to_string());
                }
                s
            }
        };
        body + "\r\n"
    }
}

/// Converts a 10-bit reading to the paper's [0, 1].
pub fn reading_to_unit(raw: u16) -> f32 {
    f32::from(raw.min(MAX_READING)) / f32::from(MAX_READING)
}

/// Converts a reading in [0, 1] to 10 bits (rounded; out-of-range values saturate).
pub fn unit_to_reading(value: f32) -> u16 {
    if value.is_nan() {
        return 0;
    }
    (value.clamp(0.0, 1.0) * f32::from(MAX_READING)).round() as u16
}

/// Strips the line ending (CR, LF or both, as drivers differ) and checks the bytes.
fn trim_line(line: &str) -> Result<&str, ProtocolError> {
    let line = line.trim_end_matches(['\r', '\n']);
    if line.is_empty() {
        return Err(ProtocolError::Empty);
    }
    if line.len() > MAX_LINE {
        return Err(ProtocolError::TooLong(MAX_LINE));
    }
    if !line.bytes().all(|b| (0x20..0x7f).contains(&b)) {
        return Err(ProtocolError::NotAscii(line.to_owned()));
    }
    Ok(line)
}

fn count(letter: char, values: &[&str], expected: usize) -> Result<(), ProtocolError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(ProtocolError::FieldCount {
            letter,
            expected,
            got: values.len(),
        })
    }
}

fn number(
    letter: char,
    index: usize,
    text: &str,
    min: i64,
    max: i64,
) -> Result<i64, ProtocolError> {
    // Plain decimal only: `+5`, ` 5` or `0x5` are noise, not numbers the robot sends.
    let digits = text.strip_prefix('-').unwrap_or(text);
    let value =
        if !digits.is_empty() && digits.len() <= 11 && digits.bytes().all(|b| b.is_ascii_digit()) {
            text.parse::<i64>().ok()
        } else {
            None
        };
    let value = value.ok_or_else(|| ProtocolError::NotANumber {
        letter,
        index,
        text: text.to_owned(),
    })?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ProtocolError::OutOfRange {
            letter,
            index,
            value,
            min,
            max,
        })
    }
}
