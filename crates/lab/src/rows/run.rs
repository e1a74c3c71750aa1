//! The three tables of runs: one summary row per run phase ([`Run`]), one curve row per
//! avoidance move ([`Curve`]), one trace row per recorded pose ([`Trace`]).

use serde::Serialize;

use crate::experiment::{RunResult, TrainResult};

/// One phase of a run: its final indicators.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Run {
    /// The learner's or controller's name.
    pub name: String,
    /// The run's seed.
    pub seed: u64,
    /// `run`, `learning` or `test`.
    pub phase: &'static str,
    /// Avoidance moves.
    pub avoidance_moves: u32,
    /// Control steps, both behaviours.
    pub steps: u32,
    /// Moves reinforced +1.
    pub positive: u32,
    /// Moves reinforced -1.
    pub negative: u32,
    /// Obstacle encounters.
    pub encounters: u32,
    /// L+.
    pub l_plus: f32,
    /// L-.
    pub l_minus: f32,
    /// G.
    pub g: f32,
    /// Net forward distance, mm.
    pub distance_mm: f32,
    /// Learning updates made (0 in a test or a controller's run).
    pub updates: u64,
    /// The learner's memory figure (% of non-null table entries, or connections).
    pub memory: f32,
}

/// The running indicators after one avoidance move of a run phase.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Curve {
    /// The learner's or controller's name.
    pub name: String,
    /// The run's seed.
    pub seed: u64,
    /// `run`, `learning` or `test`.
    pub phase: &'static str,
    /// The avoidance move, from 1.
    #[serde(rename = "move")]
    pub move_: u32,
    /// Running L+.
    pub l_plus: f32,
    /// Running L-.
    pub l_minus: f32,
    /// Running G.
    pub g: f32,
    /// Running net forward distance, mm.
    pub distance_mm: f32,
}

/// One recorded pose of a run phase.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Trace {
    /// The learner's or controller's name.
    pub name: String,
    /// The run's seed.
    pub seed: u64,
    /// `run`, `learning` or `test`.
    pub phase: &'static str,
    /// The control step, from 0 (the start pose).
    pub step: u32,
    /// x, mm.
    pub x: f32,
    /// y, mm.
    pub y: f32,
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f32,
}

/// The rows of the three tables, phase after phase.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunTables {
    /// One row per run phase.
    pub runs: Vec<Run>,
    /// One row per avoidance move of each phase that kept its curve.
    pub curves: Vec<Curve>,
    /// One row per pose of each phase that recorded its trace.
    pub traces: Vec<Trace>,
}

impl RunTables {
    /// Adds phase `phase` of the run of `name`, with its learner's updates and memory figure.
    pub fn phase(
        &mut self,
        name: &str,
        phase: &'static str,
        r: &RunResult,
        updates: u64,
        memory: f32,
    ) {
        let i = &r.indicators;
        self.runs.push(Run {
            name: name.to_owned(),
            seed: r.seed,
            phase,
            avoidance_moves: i.avoidance_moves,
            steps: i.steps,
            positive: i.positive,
            negative: i.negative,
            encounters: i.encounters,
            l_plus: i.l_plus(),
            l_minus: i.l_minus(),
            g: i.g(),
            distance_mm: i.distance_mm,
            updates,
            memory,
        });
        self.curves
            .extend(r.curve.iter().enumerate().map(|(k, p)| Curve {
                name: name.to_owned(),
                seed: r.seed,
                phase,
                move_: k as u32 + 1,
                l_plus: p.l_plus,
                l_minus: p.l_minus,
                g: p.g,
                distance_mm: p.distance_mm,
            }));
        self.traces
            .extend(r.trace.iter().enumerate().map(|(k, p)| Trace {
                name: name.to_owned(),
                seed: r.seed,
                phase,
                step: k as u32,
                x: p.x,
                y: p.y,
                heading: p.heading,
            }));
    }

    /// Adds a training run of `name`: its learning and its test phase.
    pub fn train(&mut self, name: &str, r: &TrainResult) {
        let memory = r.memory.figure();
        self.phase(name, "learning", &r.learning, r.updates, memory);
        self.phase(name, "test", &r.test, 0, memory);
    }
}
