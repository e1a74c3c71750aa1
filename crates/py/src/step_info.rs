//! The info dict of an environment step, as a typed report: `pythonize` turns it into the dict
//! Gymnasium's `reset` and `step` return.

use serde::Serialize;

use crate::env::{EnvCore, Transition};

/// The episode's indicators so far and, after a step, what the step did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepInfo {
    /// Avoidance moves so far.
    pub avoidance_moves: u32,
    /// Control steps so far, both behaviours.
    pub control_steps: u32,
    /// L+ so far.
    pub l_plus: f32,
    /// L- so far.
    pub l_minus: f32,
    /// G so far.
    pub g: f32,
    /// Net forward travel so far, mm.
    pub distance_mm: f32,
    /// What the step did (not after a reset).
    #[serde(flatten)]
    pub step: Option<StepDone>,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepDone {
    /// Control steps the forward behaviour ran after the move.
    pub forward_steps: u32,
    /// Net travel along the heading during the whole step, mm.
    pub forward_mm: f32,
    /// Whether the commanded move was an avoidance move.
    pub avoidance: bool,
    /// Whether the body touched an obstacle during the step.
    pub contact: bool,
}

impl StepInfo {
    /// The info of `env`, after the transition `t` (none after a reset).
    pub fn new(env: &EnvCore, t: Option<&Transition>) -> Self {
        let i = env.indicators();
        Self {
            avoidance_moves: i.avoidance_moves,
            control_steps: i.steps,
            l_plus: i.l_plus(),
            l_minus: i.l_minus(),
            g: i.g(),
            distance_mm: i.distance_mm,
            step: t.map(|t| StepDone {
                forward_steps: t.forward_steps,
                forward_mm: t.forward_mm,
                avoidance: t.avoidance,
                contact: t.contact,
            }),
        }
    }
}
