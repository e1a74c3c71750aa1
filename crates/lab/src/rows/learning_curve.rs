//! One row per learner and learning move of a comparison: the learning curves over the seeds.

use serde::Serialize;

use crate::compare::{self, Comparison};
use crate::experiment::CurvePoint;
use crate::stats::MeanStd;

/// The running indicators of a learner's learning sessions at one move, over the seeds still
/// learning then (a cell stops when it has learned).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LearningCurve {
    /// The learner's name.
    pub learner: &'static str,
    /// The learning move, from 1.
    #[serde(rename = "move")]
    pub move_: u32,
    /// Seeds still learning at that move.
    pub n: u32,
    /// Mean running L+.
    pub l_plus_mean: f64,
    /// Its standard deviation.
    pub l_plus_std: f64,
    /// Mean running L-.
    pub l_minus_mean: f64,
    /// Its standard deviation.
    pub l_minus_std: f64,
    /// Mean running G.
    pub g_mean: f64,
    /// Its standard deviation.
    pub g_std: f64,
    /// Mean running distance, mm.
    pub distance_mm_mean: f64,
    /// Its standard deviation.
    pub distance_mm_std: f64,
}

impl LearningCurve {
    /// The curves of every learner of `c` (the references do not learn), learner by learner,
    /// move by move; empty when the cells kept no curve.
    pub fn all(c: &Comparison) -> Vec<Self> {
        let mut out = Vec::new();
        for row in &c.rows {
            let compare::Subject::Learner(_) = row.subject else {
                continue;
            };
            let of: Vec<&compare::Cell> = c
                .cells
                .iter()
                .filter(|x| x.subject == row.subject)
                .collect();
            let longest = of.iter().map(|x| x.curve.len()).max().unwrap_or(0);
            for m in 0..longest {
                let points: Vec<&CurvePoint> = of.iter().filter_map(|x| x.curve.get(m)).collect();
                let stat =
                    |f: fn(&CurvePoint) -> f32| MeanStd::of(points.iter().map(|p| f64::from(f(p))));
                let (l_plus, l_minus) = (stat(|p| p.l_plus), stat(|p| p.l_minus));
                let (g, distance) = (stat(|p| p.g), stat(|p| p.distance_mm));
                out.push(Self {
                    learner: row.subject.name(),
                    move_: m as u32 + 1,
                    n: points.len() as u32,
                    l_plus_mean: l_plus.mean,
                    l_plus_std: l_plus.std,
                    l_minus_mean: l_minus.mean,
                    l_minus_std: l_minus.std,
                    g_mean: g.mean,
                    g_std: g.std,
                    distance_mm_mean: distance.mean,
                    distance_mm_std: distance.std,
                });
            }
        }
        out
    }
}
