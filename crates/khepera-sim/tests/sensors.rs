//! Guards the infra-red sensor model: readings in [0, 1] on the 10-bit grid, no jumps when a
//! pen crosses a cone, monotone in distance, the gain-1 response of 2 cm / 5 cm, and the
//! heterogeneity of the paper's figure 2.

mod common;

use khepera_sim::{Obstacle, Pose, SimConfig, Simulator, sensor_response};

/// A big empty square with an 8 mm pen at `pen`, the robot starting at its centre.
fn pen_arena(pen: [f32; 2]) -> khepera_sim::Arena {
    common::square(
        1000.0,
        vec![Obstacle::Cylinder {
            center: pen,
            radius: 4.0,
        }],
        Pose::new(500.0, 500.0, 0.0),
    )
}

/// A noiseless robot at the centre of [`pen_arena`].
fn with_pen(config: &SimConfig, pen: [f32; 2]) -> Simulator {
    Simulator::new(&pen_arena(pen), config.noiseless(), 0)
}

/// The largest change of any reading between consecutive headings when the robot turns from
/// -60° to 60° in steps of `step_deg` with the pen ahead at `gap` mm, and the peak reading.
fn sweep(config: &SimConfig, gap: f32, step_deg: f32) -> (f32, f32) {
    let distance = 27.5 + gap + 4.0;
    let mut sim = with_pen(config, [500.0 + distance, 500.0]);
    let at = |sim: &mut Simulator, deg: f32| {
        sim.place(Pose::new(500.0, 500.0, deg.to_radians()))
            .unwrap();
        sim.sensors()
    };
    let mut previous = at(&mut sim, -60.0);
    let (mut worst, mut peak) = (0.0f32, 0.0f32);
    for i in 1..=(120.0 / step_deg) as usize {
        let now = at(&mut sim, -60.0 + i as f32 * step_deg);
        for k in 0..8 {
            worst = worst.max((now[k] - previous[k]).abs());
            peak = peak.max(now[k]);
        }
        previous = now;
    }
    (worst, peak)
}

#[test]
fn a_pen_crossing_a_cone_changes_readings_without_jumps() {
    // Turning the robot sweeps the fixed pen across sensors 2 to 5's cones.
    let config = SimConfig::default();
    for gap in [5.0f32, 10.0, 20.0, 35.0] {
        let (coarse, peak) = sweep(&config, gap, 0.1);
        let (fine, _) = sweep(&config, gap, 0.02);
        assert!(peak > 0.1, "the pen at {gap} mm was never seen");
        assert!(
            fine <= 0.02,
            "a reading changed by {fine} in 0.02° (gap {gap} mm)"
        );
        // A jump would not shrink with the step; a continuous response shrinks with it (down to
        // the quantisation's couple of counts).
        assert!(
            fine < 0.6 * coarse + 2.0 / 1023.0,
            "steps of {coarse} (0.1°) and {fine} (0.02°) at gap {gap} mm: a discontinuity"
        );
    }
}

#[test]
fn readings_fall_monotonically_with_distance() {
    let config = SimConfig::default();
    let walls = sensor_response::wall_response(&config);
    for k in 0..8 {
        for pair in walls.readings.windows(2) {
            assert!(pair[1][k] <= pair[0][k], "sensor {}: {pair:?}", k + 1);
        }
    }
    // A pen backing away along sensor 4's axis.
    let mut last = f32::INFINITY;
    for gap in 4..60 {
        let sim = with_pen(&config, [500.0 + 24.5 + gap as f32 + 4.0, 500.0 - 5.5]);
        let reading = sim.sensors()[3];
        assert!(reading <= last, "pen at {gap} mm: {reading} after {last}");
        last = reading;
    }
    assert_eq!(last, 0.0);
}

#[test]
fn a_gain_1_sensor_saturates_near_2_cm_and_fades_out_by_5_cm() {
    let mut config = SimConfig::default();
    config.sensor.gains = [1.0; 8];
    let table = sensor_response::wall_response_at(&config, &[10.0, 18.0, 20.0, 30.0, 45.0, 50.0]);
    for k in 0..8 {
        let column: Vec<f32> = table.readings.iter().map(|r| r[k]).collect();
        assert_eq!(column[0], 1.0);
        assert_eq!(column[1], 1.0);
        assert!(column[2] > 0.9, "{column:?}");
        assert!(column[3] > 0.2 && column[3] < 0.7, "{column:?}");
        assert!(column[4] < 0.05, "{column:?}");
        assert_eq!(column[5], 0.0);
    }
}

#[test]
fn figure_2_heterogeneity() {
    let pen = sensor_response::pen_response(&SimConfig::default());
    let m = pen.maxima;
    assert_eq!(m[3], 1.0, "sensor 4: {m:?}");
    assert_eq!(m[7], 1.0, "sensor 8: {m:?}");
    assert!(
        (0.35..=0.45).contains(&m[4]),
        "sensor 5 reads about 0.4: {m:?}"
    );
    for k in [0, 1, 2, 5, 6] {
        assert!(
            m[k] > m[4] && m[k] < 0.95,
            "sensor {} lies between: {m:?}",
            k + 1
        );
    }
    // Each maximum occurs with the pen roughly in front of the sensor.
    let headings = SimConfig::default().sensor.headings_deg;
    for (k, (bearing, heading)) in pen.bearings_deg.iter().zip(headings).enumerate() {
        let off = (bearing - heading + 540.0).rem_euclid(360.0) - 180.0;
        assert!(off.abs() < 20.0, "sensor {}: max at {bearing}°", k + 1);
    }
}

#[test]
fn collision_threshold_falls_within_2_cm_of_a_wall() {
    let rows = sensor_response::facing_wall(&SimConfig::default(), &[3.0, 8.0, 20.0, 40.0]);
    let front = |r: &[f32; 8]| r[..6].iter().sum::<f32>();
    assert!(front(&rows[0]) > 2.9 && front(&rows[1]) > 2.9, "{rows:?}");
    assert!(front(&rows[2]) < 2.9, "{rows:?}");
    assert!(front(&rows[3]) < 0.5, "{rows:?}");
}

#[test]
fn readings_are_10_bit_and_noise_is_small_and_seeded() {
    let config = SimConfig::default();
    let pen = [500.0 + 27.5 + 15.0 + 4.0, 500.0];
    let clean = with_pen(&config, pen).sensors();
    let arena = pen_arena(pen);
    let mut a = Simulator::new(&arena, config.clone(), 5);
    let mut b = Simulator::new(&arena, config.clone(), 5);
    let mut differs = false;
    for _ in 0..50 {
        a.place(Pose::new(500.0, 500.0, 0.0)).unwrap();
        b.place(Pose::new(500.0, 500.0, 0.0)).unwrap();
        let (ra, rb) = (a.sensors(), b.sensors());
        assert_eq!(ra, rb);
        for k in 0..8 {
            assert!((0.0..=1.0).contains(&ra[k]));
            let level = ra[k] * 1023.0;
            assert!(
                (level - level.round()).abs() < 1e-3,
                "{} is off the grid",
                ra[k]
            );
            assert!((ra[k] - clean[k]).abs() <= 0.06 * clean[k] + 0.004);
            differs |= ra[k] != clean[k];
        }
    }
    assert!(differs, "noise never showed");
}
