//! The simulated robot and the simulator's noise.

use khepera_sim::{RobotModel, SimConfig};
use serde::{Deserialize, Serialize};

use super::SettingsError;

/// `robot_model`, `wheel_noise`, `sensor_gain_noise`, `sensor_offset_noise`. A noise left
/// `None` is the robot model's.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimSettings {
    /// The robot simulated (`khepera1` or `epuck`).
    pub robot_model: RobotModel,
    /// Each wheel's speed is multiplied by U(1 - F, 1 + F) every control step.
    pub wheel_noise: Option<f32>,
    /// Each sensor reading is multiplied by U(1 - F, 1 + F) every step.
    pub sensor_gain_noise: Option<f32>,
    /// Then U(-F, F) is added to each reading.
    pub sensor_offset_noise: Option<f32>,
}

impl SimSettings {
    /// Checks each noise given, naming the first out of its range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.resolve().map(|_| ())
    }

    /// The robot model's simulator with these noise levels.
    pub fn resolve(&self) -> Result<SimConfig, SettingsError> {
        type Field = fn(&mut SimConfig) -> &mut f32;
        let noises: [(&'static str, Option<f32>, Field); 3] = [
            ("wheel_noise", self.wheel_noise, |s| {
                &mut s.drive.speed_noise
            }),
            ("sensor_gain_noise", self.sensor_gain_noise, |s| {
                &mut s.sensor.gain_noise
            }),
            ("sensor_offset_noise", self.sensor_offset_noise, |s| {
                &mut s.sensor.offset_noise
            }),
        ];
        let mut sim = self.robot_model.sim_config();
        for (field, value, place) in noises {
            if let Some(f) = value {
                *place(&mut sim) = f;
                sim.validate()
                    .map_err(|e| SettingsError::new(field, format!("{f}: {e}")))?;
            }
        }
        Ok(sim)
    }
}
