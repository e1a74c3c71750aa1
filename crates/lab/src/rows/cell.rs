//! One row per (subject, seed) of a comparison: the columns of `khepera compare --csv`.

use qlearn::Memory;
use serde::Serialize;

use super::text;
use crate::compare::{self, CompareConfig, Comparison};

/// A comparison's cell, as `khepera compare --csv` writes it (in this column order) and
/// Python's `cells` table holds it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Cell {
    /// The learner's or reference's name.
    pub subject: &'static str,
    /// The cell's seed.
    pub seed: u64,
    /// Real learning moves at the first passing test; `never` (text) or missing if none.
    #[serde(serialize_with = "text::count_or_never")]
    pub moves_to_learn: Option<u32>,
    /// Real learning moves made.
    pub moves: u32,
    /// Learning updates made.
    pub updates: u64,
    /// `table_percent`, `connections`, or empty for a reference.
    pub memory_kind: &'static str,
    /// The memory's figure (% of non-null table entries, or connections); missing for a
    /// reference.
    #[serde(serialize_with = "text::real_or_empty")]
    pub memory: Option<f32>,
    /// Frozen tests run.
    pub tests: u32,
    /// Whether the reported test passes the criterion.
    pub passed: bool,
    /// Pooled L+ of the reported test (the passing one, or the last one).
    #[serde(serialize_with = "text::real")]
    pub l_plus: f32,
    /// Pooled L- of that test.
    #[serde(serialize_with = "text::real")]
    pub l_minus: f32,
    /// Pooled G of that test.
    #[serde(serialize_with = "text::real")]
    pub g: f32,
    /// Mean net forward distance per test run, mm.
    #[serde(serialize_with = "text::real")]
    pub distance_mm_per_run: f32,
    /// The Braitenberg vehicle's distance per run in the same test sessions, mm.
    #[serde(serialize_with = "text::real")]
    pub reference_mm_per_run: f32,
    /// The test's behaviour class (figure 47).
    pub class: &'static str,
    /// Simulated control steps, learning and tests.
    pub steps: u64,
}

/// The columns of a cell that Python's `cells` table adds to the CSV's.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CellDetail {
    /// `learner` or `reference`.
    pub kind: &'static str,
    /// Whether the cell learned (passed a test within the budget).
    pub learned: bool,
    /// Robot seconds to learn; missing if never.
    pub learning_time_s: Option<f64>,
    /// Whether the memory is a look-up table's.
    pub memory_is_table: bool,
    /// Pooled avoidance moves of the reported test.
    pub test_moves: u32,
}

impl Cell {
    /// The row of `cell`.
    pub fn of(cell: &compare::Cell) -> Self {
        let a = &cell.after;
        Self {
            subject: cell.subject.name(),
            seed: cell.seed,
            moves_to_learn: cell.moves_to_learn,
            moves: cell.moves,
            updates: cell.updates,
            memory_kind: match cell.memory {
                Some(Memory::Table { .. }) => "table_percent",
                Some(Memory::Connections(_)) => "connections",
                None => "",
            },
            memory: cell.memory.map(|m| m.figure()),
            tests: cell.tests,
            passed: cell.passed,
            l_plus: a.l_plus(),
            l_minus: a.l_minus(),
            g: a.g(),
            distance_mm_per_run: a.distance_per_run_mm(),
            reference_mm_per_run: cell.reference_mm,
            class: cell.class.name(),
            steps: cell.steps,
        }
    }

    /// The rows of every cell of `c`, in its order.
    pub fn all(c: &Comparison) -> Vec<Self> {
        c.cells.iter().map(Self::of).collect()
    }
}

impl CellDetail {
    /// The detail of `cell`, compared under `config`.
    pub fn of(cell: &compare::Cell, config: &CompareConfig) -> Self {
        Self {
            kind: super::subject::kind(cell.subject),
            learned: cell.moves_to_learn.is_some(),
            learning_time_s: cell.learning_time_s(config),
            memory_is_table: matches!(cell.memory, Some(Memory::Table { .. })),
            test_moves: cell.after.avoidance_moves,
        }
    }

    /// The details of every cell of `c`, in its order.
    pub fn all(c: &Comparison) -> Vec<Self> {
        c.cells.iter().map(|x| Self::of(x, &c.config)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_formats_get_never_empty_and_rust_floats() {
        let row = Cell {
            l_plus: 0.0,
            g: 0.73348004,
            distance_mm_per_run: 1e16,
            ..Cell::default()
        };
        let text = serde_json::to_value(&row).expect("a row serializes");
        assert_eq!(text["moves_to_learn"], "never");
        assert_eq!(text["memory"], "");
        assert_eq!(text["l_plus"], "0");
        assert_eq!(text["g"], "0.73348004");
        assert_eq!(text["distance_mm_per_run"], "10000000000000000");
        let learned = Cell {
            moves_to_learn: Some(50),
            memory: Some(0.515625),
            ..Cell::default()
        };
        let text = serde_json::to_value(&learned).expect("a row serializes");
        assert_eq!(text["moves_to_learn"], 50);
        assert_eq!(text["memory"], "0.515625");
    }
}
