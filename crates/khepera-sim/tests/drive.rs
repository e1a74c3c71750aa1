//! Guards the differential-drive kinematics: speed units, wheel base, clamping, arcs, the
//! step report, and that turning on the spot next to a wall never moves the robot.

mod common;

use khepera_sim::{Obstacle, Pose, SimConfig, Simulator, WheelCommand};

fn exact() -> SimConfig {
    SimConfig::default().noiseless()
}

fn open_field(start: Pose) -> Simulator {
    Simulator::new(&common::square(2000.0, Vec::new(), start), exact(), 0)
}

#[test]
fn straight_line_at_8_mm_per_s_per_unit_for_200_ms() {
    let mut sim = open_field(Pose::new(1000.0, 1000.0, 0.0));
    let report = sim.step(WheelCommand::new(10, 10));
    assert!((report.forward_mm - 16.0).abs() < 1e-4, "{report:?}");
    assert!(!report.contact);
    let pose = sim.pose();
    assert!(
        (pose.x - 1016.0).abs() < 1e-3 && (pose.y - 1000.0).abs() < 1e-3,
        "{pose:?}"
    );
    let report = sim.step(WheelCommand::new(-10, -10));
    assert!((report.forward_mm + 16.0).abs() < 1e-4, "{report:?}");
}

#[test]
fn spinning_turns_by_the_wheel_base_and_stays_put() {
    let mut sim = open_field(Pose::new(1000.0, 1000.0, 0.0));
    let report = sim.step(WheelCommand::new(-10, 10));
    let expected = 2.0 * 80.0 * 0.2 / 53.0;
    let pose = sim.pose();
    assert!((pose.heading - expected).abs() < 1e-5, "{pose:?}");
    assert_eq!((pose.x, pose.y), (1000.0, 1000.0));
    assert_eq!(report.forward_mm, 0.0);
}

#[test]
fn arcs_end_on_the_exact_circle() {
    let mut sim = open_field(Pose::new(1000.0, 1000.0, 0.0));
    sim.step(WheelCommand::new(20, 40));
    let (v, w) = (30.0f32 * 8.0, 20.0f32 * 8.0 / 53.0);
    let (r, t) = (v / w, w * 0.2);
    let pose = sim.pose();
    assert!((pose.x - (1000.0 + r * t.sin())).abs() < 1e-3, "{pose:?}");
    assert!(
        (pose.y - (1000.0 + r * (1.0 - t.cos()))).abs() < 1e-3,
        "{pose:?}"
    );
    assert!((pose.heading - t).abs() < 1e-5);
}

#[test]
fn commands_are_clamped_to_the_maximum_speed() {
    let mut sim = open_field(Pose::new(1000.0, 1000.0, 0.0));
    let report = sim.step(WheelCommand::new(1000, 1000));
    assert!(
        (report.forward_mm - 127.0 * 8.0 * 0.2).abs() < 1e-3,
        "{report:?}"
    );
}

#[test]
fn wheel_noise_is_small_and_seeded() {
    let arena = common::square(2000.0, Vec::new(), Pose::new(1000.0, 1000.0, 0.0));
    let run = |seed| {
        let mut sim = Simulator::new(&arena, SimConfig::default(), seed);
        (0..5)
            .map(|_| sim.step(WheelCommand::new(50, 50)).forward_mm)
            .collect::<Vec<_>>()
    };
    let a = run(1);
    assert_eq!(a, run(1));
    assert_ne!(a, run(2));
    for d in a {
        assert!((d - 80.0).abs() <= 0.05 * 80.0 + 1e-3, "{d}");
    }
}

#[test]
fn blocked_moves_report_contact_and_less_progress() {
    let arena = common::square(
        400.0,
        vec![Obstacle::Box {
            center: [300.0, 200.0],
            size: [40.0, 200.0],
            angle_deg: 0.0,
        }],
        Pose::new(200.0, 200.0, 0.0),
    );
    let mut sim = Simulator::new(&arena, exact(), 0);
    // 52.5 mm of free travel before the body meets the box's face at x = 280.
    let report = sim.step(WheelCommand::new(50, 50));
    assert!(report.contact, "{report:?}");
    assert!((report.forward_mm - 52.25).abs() < 0.05, "{report:?}");
    // Pushing on only slides (nowhere here) and spinning on the spot never moves the body.
    let report = sim.step(WheelCommand::new(50, 50));
    assert!(report.forward_mm.abs() < 0.01, "{report:?}");
    let before = sim.pose();
    sim.step(WheelCommand::new(-30, 30));
    assert_eq!((sim.pose().x, sim.pose().y), (before.x, before.y));
    // At 45° it slides along the face.
    sim.place(Pose::from_degrees(250.0, 150.0, 45.0)).unwrap();
    let report = sim.step(WheelCommand::new(60, 60));
    assert!(report.contact && report.forward_mm > 20.0, "{report:?}");
    assert!(
        sim.pose().x <= 252.5 - 0.2 && sim.pose().y > 170.0,
        "{:?}",
        sim.pose()
    );
}
