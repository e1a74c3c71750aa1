//! How much of each kind of file a reader takes in.

/// The most bytes a reader takes from one kind of file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// The kind of file, with its article, for errors: `an arena file`.
    pub what: &'static str,
    /// The largest size read, bytes.
    pub bytes: u64,
}

impl Limit {
    /// Arena TOML files: 4 MiB, about twice an arena at the geometry limits (10,000 wall
    /// points and 10,000 obstacles written out in full); the built-in arenas are under 2 KB.
    pub const ARENA: Self = Self {
        what: "an arena file",
        bytes: 4 << 20,
    };
    /// Model files: 16 MiB; the largest learner's model (Dyna-Q with a full world model) is
    /// far below 1 MiB.
    pub const MODEL: Self = Self {
        what: "a model file",
        bytes: 16 << 20,
    };
    /// Recordings: 512 MiB, read whole into memory; at about 500 bytes per control step that
    /// is a million steps, 58 hours of robot time at 200 ms a step.
    pub const RECORDING: Self = Self {
        what: "a recording",
        bytes: 512 << 20,
    };

    /// The limit in binary units, e.g. `4 MiB`.
    pub fn human(&self) -> String {
        match self.bytes {
            b if b >= 1 << 30 && b % (1 << 30) == 0 => format!("{} GiB", b >> 30),
            b if b >= 1 << 20 && b % (1 << 20) == 0 => format!("{} MiB", b >> 20),
            b if b >= 1 << 10 && b % (1 << 10) == 0 => format!("{} KiB", b >> 10),
            b => format!("{b} bytes"),
        }
    }
}
