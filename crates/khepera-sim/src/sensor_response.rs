//! The data of the paper's figure 2: how each sensor responds to a pen and to a wall.
//!
//! Every function here runs the real sensor model of [`crate::Simulator`] (without noise, but
//! quantised as the robot reports), so what it tabulates is what the learners see.

use qlearn::{SENSORS, Situation};
use serde::{Deserialize, Serialize};

use crate::arena::Arena;
use crate::config::SimConfig;
use crate::obstacle::Obstacle;
use crate::pose::Pose;
use crate::simulator::Simulator;

/// Half the side of the square walls around the test rig, mm: far out of sensor range.
const RIG_HALF_SIZE: f32 = 500.0;

/// Figure 2: each sensor's maximum reading for a pen rotating around the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PenResponse {
    /// Gap between the body and the pen's surface, mm.
    pub gap_mm: f32,
    /// The pen's diameter, mm.
    pub pen_diameter_mm: f32,
    /// Each sensor's maximum reading over the whole turn.
    pub maxima: [f32; SENSORS],
    /// The pen's bearing (robot frame, degrees counter-clockwise from forward) where each
    /// maximum occurs: the direction of figure 2's segments.
    pub bearings_deg: [f32; SENSORS],
}

/// Each sensor's reading versus the distance of a flat wall square to its heading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallResponse {
    /// Wall distances from the sensor, mm.
    pub distances_mm: Vec<f32>,
    /// `readings[i][k]`: sensor `k`'s reading with the wall `distances_mm[i]` in front of it
    /// (NaN where the wall would cut into the body).
    pub readings: Vec<[f32; SENSORS]>,
}

/// A rig: square walls far away, the robot at the origin facing +x, and `obstacles`.
fn rig(obstacles: Vec<Obstacle>) -> Arena {
    let h = RIG_HALF_SIZE;
    Arena {
        name: "sensor-rig".to_owned(),
        walls: vec![[-h, -h], [h, -h], [h, h], [-h, h]],
        obstacles,
        starts: vec![Pose::new(0.0, 0.0, 0.0)],
    }
}

/// Figure 2 with the paper's setting: an 8 mm pen 2 cm from the body, sampled every 0.25°.
pub fn pen_response(config: &SimConfig) -> PenResponse {
    pen_response_at(config, 20.0, 8.0, 1440)
}

/// Figure 2 for a pen of `pen_diameter_mm` at `gap_mm` from the body, at `samples` bearings
/// evenly spread over the turn.
pub fn pen_response_at(
    config: &SimConfig,
    gap_mm: f32,
    pen_diameter_mm: f32,
    samples: u32,
) -> PenResponse {
    let radius = pen_diameter_mm / 2.0;
    let distance = config.body.radius_mm + gap_mm + radius;
    let arena = rig(vec![Obstacle::Cylinder {
        center: [distance, 0.0],
        radius,
    }]);
    let mut response = PenResponse {
        gap_mm,
        pen_diameter_mm,
        maxima: [0.0; SENSORS],
        bearings_deg: [0.0; SENSORS],
    };
    let Ok(mut simulator) = Simulator::try_new(&arena, config.noiseless(), 0) else {
        response.maxima = [f32::NAN; SENSORS];
        return response;
    };
    for i in 0..samples.max(1) {
        let bearing = 360.0 * i as f32 / samples.max(1) as f32 - 180.0;
        // Turning the robot by -bearing puts the fixed pen at +bearing in the robot frame.
        if simulator
            .place(Pose::from_degrees(0.0, 0.0, -bearing))
            .is_err()
        {
            continue;
        }
        for (k, &value) in simulator.sensors().iter().enumerate() {
            if value > response.maxima[k] {
                response.maxima[k] = value;
                response.bearings_deg[k] = bearing;
            }
        }
    }
    response
}

/// Reading versus wall distance for every sensor, at 5, 6, ..., 60 mm.
pub fn wall_response(config: &SimConfig) -> WallResponse {
    let distances: Vec<f32> = (5..=60).map(|d| d as f32).collect();
    wall_response_at(config, &distances)
}

/// Reading versus wall distance for every sensor, at `distances_mm` from the sensor.
pub fn wall_response_at(config: &SimConfig, distances_mm: &[f32]) -> WallResponse {
    let config = config.noiseless();
    let readings = distances_mm
        .iter()
        .map(|&d| {
            let mut row = [f32::NAN; SENSORS];
            for (k, value) in row.iter_mut().enumerate() {
                let [x, y] = config.sensor.positions_mm[k];
                let heading = config.sensor.headings_deg[k];
                let (s, c) = libm::sincosf(heading.to_radians());
                // A 10 mm thick, 400 mm long board whose near face is `d` ahead of the sensor.
                let thickness = 10.0;
                let offset = d + thickness / 2.0;
                let wall = Obstacle::Box {
                    center: [x + c * offset, y + s * offset],
                    size: [thickness, 400.0],
                    angle_deg: heading,
                };
                if let Ok(simulator) = Simulator::try_new(&rig(vec![wall]), config.clone(), 0) {
                    *value = simulator.sensors()[k];
                }
            }
            row
        })
        .collect();
    WallResponse {
        distances_mm: distances_mm.to_vec(),
        readings,
    }
}

/// The eight readings with the robot facing a flat wall `gap` mm from its body, for each of
/// `gaps_mm`: what the reinforcement function's "collision" threshold (front sum above 2.90)
/// means in distance. NaN rows where the gap is not positive.
pub fn facing_wall(config: &SimConfig, gaps_mm: &[f32]) -> Vec<Situation> {
    let config = config.noiseless();
    gaps_mm
        .iter()
        .map(|&gap| {
            let thickness = 10.0;
            let wall = Obstacle::Box {
                center: [config.body.radius_mm + gap + thickness / 2.0, 0.0],
                size: [thickness, 400.0],
                angle_deg: 0.0,
            };
            Simulator::try_new(&rig(vec![wall]), config.clone(), 0)
                .map_or([f32::NAN; SENSORS], |s| s.sensors())
        })
        .collect()
}
