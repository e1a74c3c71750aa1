//! The byte link to a robot: any `Read + Write` port whose reads time out, plus a way to
//! throw away what was received but not read.

use std::io::{self, Read, Write};

use serialport::{ClearBuffer, SerialPort, TTYPort};

/// A port to a Khepera: reads must return `ErrorKind::TimedOut` or `WouldBlock` (or a short
/// read) rather than block for ever, as serial ports opened with a timeout do.
pub trait Link: Read + Write {
    /// Discards bytes received but not read yet, so that a late reply to an earlier attempt
    /// is not taken for the reply to the next one.
    fn discard_input(&mut self) -> io::Result<()>;
}

impl Link for TTYPort {
    fn discard_input(&mut self) -> io::Result<()> {
        self.clear(ClearBuffer::Input).map_err(io::Error::from)
    }
}

impl Link for Box<dyn SerialPort> {
    fn discard_input(&mut self) -> io::Result<()> {
        self.clear(ClearBuffer::Input).map_err(io::Error::from)
    }
}

impl<L: Link + ?Sized> Link for &mut L {
    fn discard_input(&mut self) -> io::Result<()> {
        (**self).discard_input()
    }
}

/// Whether an i/o error only means "nothing arrived in time".
pub(crate) fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::TimedOut | io::ErrorKind::WouldBlock | io::ErrorKind::Interrupted
    )
}
