//! The travel requirement of the learned criterion, on real controllers in the simulator: it
//! rejects the shuttle of section 8 (forward to an obstacle, straight back, again), which the
//! criterion of L- and L+ alone accepts, and accepts the Braitenberg vehicle.

use khepera_lab::compare::{
    CompareConfig, CriterionConfig, TravelClass, test_controller, travel_reference,
};
use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_sim::Arena;

mod common;

use common::Shuttle;

const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];

fn arena() -> Arena {
    Arena::resolve("a4").expect("built-in arena")
}

#[test]
fn the_shuttle_passes_the_old_criterion_but_not_the_travel_requirement() {
    let config = CompareConfig::default();
    let old = CriterionConfig {
        min_travel: 0.0,
        ..config.criterion
    };
    for seed in SEEDS {
        let base = RunConfig::new(arena(), seed);
        let reference = travel_reference(&base, seed, &config).expect("reference");
        let (test, _) =
            test_controller(&base, seed, &config, &mut |_| Box::new(Shuttle)).expect("test");
        assert!(
            old.passes(&test, reference),
            "seed {seed}: the shuttle avoids collisions and is rewarded (L- {}, L+ {})",
            test.l_minus(),
            test.l_plus()
        );
        assert!(
            !config.criterion.passes(&test, reference),
            "seed {seed}: the shuttle covers {} mm per run, the vehicle {reference} mm",
            test.distance_per_run_mm()
        );
        assert!(
            test.distance_per_run_mm().abs() < 0.1 * reference,
            "seed {seed}: a shuttle covers about nothing net ({} mm)",
            test.distance_per_run_mm()
        );
        assert_eq!(TravelClass::of(&test, reference), TravelClass::Small);
    }
}

#[test]
fn the_braitenberg_vehicle_passes_the_travel_criterion() {
    let config = CompareConfig::default();
    for seed in SEEDS {
        let base = RunConfig::new(arena(), seed);
        let reference = travel_reference(&base, seed, &config).expect("reference");
        let (test, _) = test_controller(&base, seed, &config, &mut |index| {
            ControllerKind::Braitenberg.build(khepera_lab::compare::test_seed(seed, index))
        })
        .expect("test");
        assert!(
            reference > 50.0,
            "seed {seed}: the vehicle travels ({reference} mm)"
        );
        assert_eq!(test.distance_per_run_mm(), reference, "the same sessions");
        assert!(
            config.criterion.passes(&test, reference),
            "seed {seed}: L- {}, L+ {}",
            test.l_minus(),
            test.l_plus()
        );
        assert_eq!(TravelClass::of(&test, reference), TravelClass::Forward);
    }
}
