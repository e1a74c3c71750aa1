//! Guards that the robot never passes through or sinks into a wall, cylinder, box or polygon,
//! head-on or glancing, even at top speed (~200 mm per control step); penetration is measured
//! independently with parry's contact query on shapes built from the arena description.

mod common;

use khepera_sim::{Arena, Obstacle, Pose, SimConfig, Simulator, WheelCommand};
use qlearn::SplitRng;

const SIDE: f32 = 600.0;
const CENTER: [f32; 2] = [300.0, 300.0];

fn obstacles() -> Vec<(&'static str, Obstacle, f32)> {
    vec![
        (
            "cylinder",
            Obstacle::Cylinder {
                center: CENTER,
                radius: 17.5,
            },
            17.5,
        ),
        (
            "box",
            Obstacle::Box {
                center: CENTER,
                size: [95.0, 60.0],
                angle_deg: 20.0,
            },
            30.0,
        ),
        (
            "polygon",
            Obstacle::Polygon {
                points: vec![[260.0, 270.0], [340.0, 280.0], [290.0, 340.0]],
            },
            25.0,
        ),
    ]
}

/// Drives at `command` for `steps` steps from `start`; returns the deepest penetration and
/// whether any step reported a contact.
fn drive(arena: &Arena, start: Pose, command: WheelCommand, steps: usize) -> (f32, bool) {
    let config = SimConfig::default();
    let radius = config.body.radius_mm;
    let shapes = common::shapes(arena);
    let mut sim = Simulator::new(arena, config, 7);
    sim.place(start).expect("start pose fits");
    let mut deepest = 0.0f32;
    let mut contact = false;
    for _ in 0..steps {
        contact |= sim.step(command).contact;
        let pose = sim.pose();
        deepest = deepest.max(common::penetration(&shapes, radius, pose));
        assert!(
            arena.walls[0][0] < pose.x && pose.x < SIDE && 0.0 < pose.y && pose.y < SIDE,
            "left the arena: {pose:?}"
        );
    }
    (deepest, contact)
}

#[test]
fn top_speed_into_every_obstacle_kind_head_on_and_glancing() {
    let full = WheelCommand::new(127, 127);
    for (kind, obstacle, half_size) in obstacles() {
        let arena = common::square(SIDE, vec![obstacle], Pose::new(80.0, 80.0, 0.0));
        // From eight directions, aimed at the centre or offset sideways so as to just graze.
        for direction in 0..8 {
            let angle = direction as f32 * core::f32::consts::FRAC_PI_4 + 0.1;
            let (s, c) = angle.sin_cos();
            for offset in [0.0, 27.5 + half_size - 4.0, -(27.5 + half_size - 4.0)] {
                let x = CENTER[0] - 170.0 * c - offset * s;
                let y = CENTER[1] - 170.0 * s + offset * c;
                let start = Pose::new(x, y, angle);
                let (deepest, contact) = drive(&arena, start, full, 3);
                assert!(contact, "{kind}: never touched from {start:?}");
                assert!(deepest < 1.0, "{kind}: sank {deepest} mm from {start:?}");
            }
        }
    }
}

#[test]
fn top_speed_into_walls_head_on_and_glancing() {
    let arena = common::square(SIDE, Vec::new(), Pose::new(300.0, 300.0, 0.0));
    for heading_deg in [0.0f32, 90.0, 180.0, -90.0, 10.0, 80.0, 135.0, 175.0, -3.0] {
        let start = Pose::from_degrees(300.0, 300.0, heading_deg);
        let (deepest, contact) = drive(&arena, start, WheelCommand::new(127, 127), 6);
        assert!(contact, "never reached the wall at {heading_deg}°");
        assert!(
            deepest < 1.0,
            "sank {deepest} mm into a wall at {heading_deg}°"
        );
    }
    // Into a corner, and reversing into a wall.
    let (deepest, _) = drive(
        &arena,
        Pose::from_degrees(300.0, 300.0, 45.0),
        WheelCommand::new(127, 127),
        6,
    );
    assert!(deepest < 1.0);
    let (deepest, contact) = drive(
        &arena,
        Pose::from_degrees(300.0, 300.0, 0.0),
        WheelCommand::new(-127, -127),
        6,
    );
    assert!(contact && deepest < 1.0);
}

#[test]
fn random_driving_never_sinks_in_any_builtin_arena() {
    for name in Arena::BUILTIN {
        let arena = Arena::resolve(name).expect("built-in arena");
        let config = SimConfig::default();
        let radius = config.body.radius_mm;
        let shapes = common::shapes(&arena);
        let mut sim = Simulator::new(&arena, config, 3);
        let mut rng = SplitRng::from_seed(11);
        for step in 0..1500 {
            let pick = |rng: &mut SplitRng| [127, -127, 60, -60, 10, 0][rng.below(6) as usize];
            let command = WheelCommand::new(pick(&mut rng), pick(&mut rng));
            sim.step(command);
            let deepest = common::penetration(&shapes, radius, sim.pose());
            assert!(deepest < 1.0, "{name}: sank {deepest} mm at step {step}");
        }
    }
}
