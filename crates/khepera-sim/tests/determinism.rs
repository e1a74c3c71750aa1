//! Guards determinism: the same arena, configuration and seed give a bit-identical trajectory
//! (pinned by a golden digest), and different seeds give different ones.

mod common;

use khepera_sim::{Arena, SimConfig, Simulator};
use qlearn::{Arbiter, Behaviour, Braitenberg};

/// FNV-1a over the bits of every pose and reading of `steps` control steps of the paper's
/// Braitenberg vehicle (forward when nothing is detected) in `a4`.
fn digest(seed: u64, steps: usize) -> u64 {
    let arena = Arena::resolve("a4").unwrap();
    run_digest(Simulator::new(&arena, SimConfig::default(), seed), steps)
}

/// The digest of [`digest`] for the simulator `sim`.
fn run_digest(mut sim: Simulator, steps: usize) -> u64 {
    let arbiter = Arbiter::default();
    let vehicle = Braitenberg::default();
    let mut hash = common::Fnv::new();
    for _ in 0..steps {
        let situation = sim.sensors();
        let command = match arbiter.behaviour(&situation) {
            Behaviour::Forward => arbiter.forward,
            Behaviour::Avoidance => vehicle.command(&situation),
        };
        let report = sim.step(command);
        let pose = sim.pose();
        for value in [pose.x, pose.y, pose.heading, report.forward_mm] {
            hash.f32(value);
        }
        for value in sim.sensors() {
            hash.f32(value);
        }
    }
    hash.0
}

/// The digest of 1,000 steps with seed 42. It changes whenever the simulation's numbers do
/// (the model, its defaults, the a4 arena, rapier or parry); after checking that such a change
/// is intended, regenerate it with
/// `cargo test -p khepera-sim --test determinism -- --nocapture golden` and paste the printed
/// value.
const GOLDEN: u64 = 0x648c_cfc8_0562_ae1f;

#[test]
fn golden_trajectory_digest() {
    let value = digest(42, 1_000);
    println!("golden digest: {value:#018x}");
    assert_eq!(
        value, GOLDEN,
        "the a4 Braitenberg trajectory changed: {value:#018x}"
    );
}

#[test]
fn same_seed_same_trajectory_different_seed_different_one() {
    assert_eq!(digest(7, 300), digest(7, 300));
    assert_ne!(digest(7, 300), digest(8, 300));
}

/// A restarted simulator is the one `Simulator::new` builds for its seed, though it shares the
/// first one's colliders, and stepping one leaves the other alone.
#[test]
fn a_restarted_simulator_runs_as_a_new_one() {
    let arena = Arena::resolve("a4").unwrap();
    let mut first = Simulator::new(&arena, SimConfig::default(), 1);
    for _ in 0..50 {
        first.step(qlearn::WheelCommand { left: 5, right: 3 });
    }
    let moved = first.pose();
    assert_eq!(run_digest(first.restarted(42), 1_000), GOLDEN);
    assert_eq!(run_digest(first.restarted(7), 300), digest(7, 300));
    assert_eq!(first.pose(), moved);
}
