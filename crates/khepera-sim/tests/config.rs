//! Guards the configuration: the defaults are valid and as documented, serialise round-trip
//! through TOML, reject unknown keys, and bad values are named before any simulator runs.

use khepera_sim::{Arena, ArenaError, SimConfig, Simulator};

#[test]
fn defaults_are_valid_and_documented() {
    let config = SimConfig::default();
    config.validate().unwrap();
    assert_eq!(config.control_step_s, 0.2);
    assert_eq!(config.body.radius_mm, 27.5);
    assert_eq!(config.drive.wheel_base_mm, 53.0);
    assert_eq!(config.drive.mm_per_s_per_unit, 8.0);
    assert_eq!(config.drive.max_speed, 127);
    assert_eq!(config.sensor.levels, 1023);
    assert_eq!(config.sensor.headings_deg[6], 180.0);
}

#[test]
fn toml_round_trip_partial_files_and_unknown_keys() {
    let config = SimConfig::default();
    let text = toml::to_string(&config).unwrap();
    assert_eq!(toml::from_str::<SimConfig>(&text).unwrap(), config);
    let partial: SimConfig =
        toml::from_str("control_step_s = 0.1\n[drive]\nmax_speed = 60\n").unwrap();
    assert_eq!(partial.control_step_s, 0.1);
    assert_eq!(partial.drive.max_speed, 60);
    assert_eq!(partial.sensor, config.sensor);
    assert!(toml::from_str::<SimConfig>("[drive]\nwheelbase = 50\n").is_err());
    assert!(toml::from_str::<SimConfig>("speed = 1\n").is_err());
}

#[test]
fn invalid_values_are_named() {
    let arena = Arena::resolve("empty").unwrap();
    let mut config = SimConfig::default();
    config.sensor.range_mm = 10.0;
    let e = Simulator::try_new(&arena, config, 0).err().unwrap();
    assert!(matches!(e, ArenaError::Config(_)));
    assert!(e.to_string().contains("sensor.range_mm"), "{e}");
    let mut config = SimConfig::default();
    config.drive.speed_noise = f32::NAN;
    assert_eq!(config.validate().unwrap_err().field, "drive.speed_noise");
    let mut config = SimConfig::default();
    config.sensor.positions_mm[2] = [40.0, 0.0];
    assert_eq!(config.validate().unwrap_err().field, "sensor.positions_mm");
}
