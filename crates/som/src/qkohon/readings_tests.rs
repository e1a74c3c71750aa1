//! Unit tests of the readings of section 6.2 ([`Readings`]' options) on hand-built maps.

use super::*;
use crate::test_support::experience;
use qlearn::{Exploration, Reward};

/// [`hand_built_with`] the readings `readings`.
fn hand_built(readings: Readings, q: impl Fn(usize) -> f32) -> QKohon<Readings> {
    hand_built_with(readings, q)
}

/// "Sensor 2 at 1": the situation neurones 2 and 10 store.
fn sensor_2() -> Situation {
    let mut s = [0.0; SENSORS];
    s[2] = 1.0;
    s
}

/// The defaults are the readings the documentation argues for.
#[test]
fn defaults() {
    let c = Readings::default();
    assert_eq!(c.neighbour_decay, NeighbourDecay::Iterations);
    assert_eq!(c.neighbour_q, NeighbourQ::Winner);
    assert_eq!(c.next_q, NextQ::ActionProbe);
    assert_eq!(c.winner_q, WinnerQ::Equation1);
    assert_eq!(c.exploration_decay, ExplorationDecay::Linear);
    assert_eq!(c.q_probe, QProbe::Absolute);
    assert!(c.torus);
}

/// Two updates: neurone 2 wins at t = 1 (neighbours 1, 3, 14, 6), neurone 10 at t = 2
/// (neighbours 9, 11, 6, 14). Returns the sensor-2 weights of neurones 9 (first touched at t = 2)
/// and 6 (touched at t = 1 and t = 2).
fn two_updates(decay: NeighbourDecay) -> (f32, f32) {
    let mut k = hand_built(
        Readings {
            neighbour_decay: decay,
            ..Readings::default()
        },
        |_| 0.0,
    );
    let s = sensor_2();
    k.learn(&experience(s, WheelCommand::new(1, -1), Reward::Zero));
    assert_eq!(k.wins()[2], 1);
    // After t = 1 neurone 6 (sensor 6 at 1) is halfway to sensor 2 at 1 (μ/1 = 0.5).
    assert!((k.neurons()[6][2] - 0.5).abs() < 1e-6);
    k.learn(&experience(s, WheelCommand::new(6, -6), Reward::Zero));
    assert_eq!(k.wins()[10], 1, "neurone 10's command is the nearer");
    assert_eq!(k.updates()[6], 2);
    assert_eq!(k.updates()[9], 1);
    (k.neurons()[9][2], k.neurons()[6][2])
}

#[test]
fn neighbour_decay_divides_mu_by_the_chosen_count() {
    // Global iterations: μ/2 for every neighbour at t = 2.
    let (n9, n6) = two_updates(NeighbourDecay::Iterations);
    assert!((n9 - 0.25).abs() < 1e-6, "{n9}");
    assert!((n6 - (0.5 + 0.25 * 0.5)).abs() < 1e-6, "{n6}");
    // The winner's count: neurone 10 wins for the first time, μ/1 for all its neighbours.
    let (n9, n6) = two_updates(NeighbourDecay::WinnerUpdates);
    assert!((n9 - 0.5).abs() < 1e-6, "{n9}");
    assert!((n6 - (0.5 + 0.5 * 0.5)).abs() < 1e-6, "{n6}");
    // The neighbour's count: 9 is updated for the first time (μ/1), 6 for the second (μ/2).
    let (n9, n6) = two_updates(NeighbourDecay::NeighbourUpdates);
    assert!((n9 - 0.5).abs() < 1e-6, "{n9}");
    assert!((n6 - (0.5 + 0.25 * 0.5)).abs() < 1e-6, "{n6}");
}

/// One rewarded update of neurone 2 (Q 0) where the next situation's greedy neurone is 10 (Q 0.8):
/// equation 1's target is 1 + 0.5·0.8 = 1.4 and the winner's Q becomes 0.9·1.4 = 1.26.
fn one_update(config: Readings) -> QKohon<Readings> {
    let mut k = hand_built(config, |n| if n == 10 { 0.8 } else { 0.0 });
    k.learn(&experience(
        sensor_2(),
        WheelCommand::new(1, -1),
        Reward::Positive,
    ));
    k
}

#[test]
fn neighbour_q_follows_the_winner_the_target_or_stays() {
    let neighbours = [1, 3, 14, 6];
    let k = one_update(Readings::default());
    for n in neighbours {
        assert!((k.neurons()[n][Q] - 0.5 * 1.26).abs() < 1e-6, "neurone {n}");
    }
    let target = one_update(Readings {
        neighbour_q: NeighbourQ::Target,
        ..Readings::default()
    });
    let unchanged = one_update(Readings {
        neighbour_q: NeighbourQ::Unchanged,
        ..Readings::default()
    });
    for n in neighbours {
        assert!(
            (target.neurons()[n][Q] - 0.5 * 1.4).abs() < 1e-6,
            "neurone {n}"
        );
        assert_eq!(unchanged.neurons()[n][Q], 0.0, "neurone {n}");
        // Their situation and action weights move the same way under every reading.
        assert_eq!(target.neurons()[n][..Q], k.neurons()[n][..Q]);
        assert_eq!(unchanged.neurons()[n][..Q], k.neurons()[n][..Q]);
    }
    // The winner is the same under all three.
    assert!((target.neurons()[2][Q] - 1.26).abs() < 1e-6);
    assert!((unchanged.neurons()[2][Q] - 1.26).abs() < 1e-6);
}

#[test]
fn winner_q_set_by_equation_1_or_pulled_by_lambda() {
    let k = one_update(Readings::default());
    assert!((k.neurons()[2][Q] - 1.26).abs() < 1e-6);
    let pulled = one_update(Readings {
        winner_q: WinnerQ::Pulled,
        ..Readings::default()
    });
    // λ·1.26 from 0.
    assert!((pulled.neurons()[2][Q] - 0.9 * 1.26).abs() < 1e-6);
    assert_eq!(pulled.neurons()[2][..Q], k.neurons()[2][..Q]);
}

#[test]
fn next_q_from_the_action_probe_or_the_nearest_situation() {
    // Neurones 2 and 10 both store sensor 2 at 1; 2 has Q -1, 10 has Q 0.8. The probe with
    // Q = +1 picks 10, the situation alone ties and goes to the lower index, 2.
    let config = |next_q| Readings {
        next_q,
        ..Readings::default()
    };
    let q = |n| match n {
        2 => -1.0,
        10 => 0.8,
        _ => 0.0,
    };
    let s = sensor_2();
    let probe = hand_built(config(NextQ::ActionProbe), q);
    assert_eq!(probe.select(&s), 10);
    assert_eq!(probe.next_q(&s), 0.8);
    let mut nearest = hand_built(config(NextQ::NearestSituation), q);
    assert_eq!(nearest.nearest_situation(&s), 2);
    assert_eq!(nearest.next_q(&s), -1.0);
    // Equation 1 then uses it: the winner (neurone 2, command (1, -1)) gets
    // -1 + 0.9·(1 + 0.5·(-1) − (−1)) = 0.35.
    nearest.learn(&experience(s, WheelCommand::new(1, -1), Reward::Positive));
    assert!((nearest.neurons()[2][Q] - 0.35).abs() < 1e-6);
}

#[test]
fn q_probe_absolute_or_one_sided() {
    // Neurone 2 (Q 0.5) and neurone 10 (Q 1.8) store the same situation: the printed distance
    // prefers 2 (|1 − 0.5| < |1 − 1.8|), the one-sided one 10 (0 < 0.5).
    let q = |n| match n {
        2 => 0.5,
        10 => 1.8,
        _ => 0.0,
    };
    let s = sensor_2();
    let absolute = hand_built(Readings::default(), q);
    assert_eq!(absolute.select(&s), 2);
    let one_sided = hand_built(
        Readings {
            q_probe: QProbe::OneSided,
            ..Readings::default()
        },
        q,
    );
    assert_eq!(one_sided.select(&s), 10);
    assert_eq!(QProbe::OneSided.distance(1.8), 0.0);
    assert_eq!(QProbe::OneSided.distance(-0.5), 1.5);
    assert!((QProbe::Absolute.distance(1.8) - 0.8).abs() < 1e-6);
}

#[test]
fn exploration_decay_linear_or_inverse() {
    let e = Exploration::new(1.0, 100);
    assert_eq!(ExplorationDecay::Linear.width_at(&e, 0), 1.0);
    assert!((ExplorationDecay::Linear.width_at(&e, 50) - 0.5).abs() < 1e-6);
    assert_eq!(ExplorationDecay::Inverse.width_at(&e, 0), 1.0);
    assert_eq!(ExplorationDecay::Inverse.width_at(&e, 1), 0.5);
    assert!((ExplorationDecay::Inverse.width_at(&e, 9) - 0.1).abs() < 1e-6);
    assert_eq!(ExplorationDecay::Inverse.width_at(&e, 99), 0.01);
    assert_eq!(ExplorationDecay::Inverse.width_at(&e, 100), 0.0);
    // In `act`: the same first command (width 1 under both), then the inverse schedule's
    // smaller noise; both draw the same stream.
    let config = |exploration_decay| Readings {
        exploration_decay,
        ..Readings::default()
    };
    let mut linear = hand_built(config(ExplorationDecay::Linear), |_| 0.0);
    let mut inverse = hand_built(config(ExplorationDecay::Inverse), |_| 0.0);
    let s = sensor_2();
    assert_eq!(linear.act(&s, true), inverse.act(&s, true));
    for _ in 0..9 {
        inverse.learn(&experience(s, WheelCommand::STOP, Reward::Zero));
    }
    // At t = 9 the noise is at most ±0.1 of 10 units around the greedy command.
    let greedy = inverse.act(&s, false);
    for _ in 0..20 {
        let c = inverse.act(&s, true);
        assert!((c.left - greedy.left).abs() <= 1, "{c:?} vs {greedy:?}");
        assert!((c.right - greedy.right).abs() <= 1, "{c:?} vs {greedy:?}");
    }
}

#[test]
fn the_default_readings_learn_as_the_paper() {
    let mut paper = QKohon::new(QKohonConfig::default(), 7);
    let mut readings = QKohon::with_rules(QKohonConfig::default(), Readings::default(), 7);
    let s = sensor_2();
    for i in 0..150 {
        let a = paper.act(&s, true);
        assert_eq!(a, readings.act(&s, true));
        let r = [Reward::Positive, Reward::Zero, Reward::Negative][i % 3];
        assert_eq!(
            paper.learn(&experience(s, a, r)),
            readings.learn(&experience(s, a, r))
        );
    }
    assert_eq!(paper.neurons(), readings.neurons());
}

#[test]
fn a_bounded_grid_gives_corners_two_neighbours() {
    let bounded = QKohon::with_rules(
        QKohonConfig::default(),
        Readings {
            torus: false,
            ..Readings::default()
        },
        3,
    );
    assert_eq!(bounded.grid(), Grid::bounded(4, 4));
    assert_eq!(
        QKohon::new(QKohonConfig::default(), 3).grid(),
        Grid::torus(4, 4)
    );
}
