//! The indicators as every result reports them: the CLI's JSON and tables, the Python dicts,
//! the real-time loop's report, the points of the learning curves.

use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::indicators::Indicators;

/// The paper's rates at some move: L+, L-, G and the distance covered.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rates {
    /// L+: avoidance moves reinforced +1 per avoidance move.
    pub l_plus: f32,
    /// L-: avoidance moves reinforced -1 per avoidance move.
    pub l_minus: f32,
    /// G: the mean nearest approach per obstacle encounter.
    pub g: f32,
    /// Net forward travel, millimetres.
    pub distance_mm: f32,
}

impl From<&Indicators> for Rates {
    fn from(i: &Indicators) -> Self {
        Self {
            l_plus: i.l_plus(),
            l_minus: i.l_minus(),
            g: i.g(),
            distance_mm: i.distance_mm,
        }
    }
}

/// A run's indicators at its end, as reported: the rates and the counts they are rates of,
/// serialised as one flat object (`l_plus`, `l_minus`, `g`, `distance_mm`, `avoidance_moves`,
/// `steps`, `encounters`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndicatorReport {
    /// L+, L-, G and the distance.
    pub rates: Rates,
    /// Avoidance moves (the `t` of L+ and L-).
    pub avoidance_moves: u32,
    /// Control steps, both behaviours.
    pub steps: u32,
    /// Obstacle encounters (the `t` of G).
    pub encounters: u32,
}

impl From<&Indicators> for IndicatorReport {
    fn from(i: &Indicators) -> Self {
        Self {
            rates: Rates::from(i),
            avoidance_moves: i.avoidance_moves,
            steps: i.steps,
            encounters: i.encounters,
        }
    }
}

// By hand rather than `#[serde(flatten)]`, which needs an allocator.
impl Serialize for IndicatorReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let r = &self.rates;
        let mut s = serializer.serialize_struct("IndicatorReport", 7)?;
        s.serialize_field("l_plus", &r.l_plus)?;
        s.serialize_field("l_minus", &r.l_minus)?;
        s.serialize_field("g", &r.g)?;
        s.serialize_field("distance_mm", &r.distance_mm)?;
        s.serialize_field("avoidance_moves", &self.avoidance_moves)?;
        s.serialize_field("steps", &self.steps)?;
        s.serialize_field("encounters", &self.encounters)?;
        s.end()
    }
}
