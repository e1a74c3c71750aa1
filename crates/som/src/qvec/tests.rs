use super::*;
use crate::test_support::{experience, reward_only};
use qlearn::Reward;

const S: Situation = [0.0, 0.1, 0.9, 0.8, 0.1, 0.0, 0.0, 0.0];
/// An obstacle behind: far (L1 3.9) from `S`.
const BEHIND: Situation = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9, 0.9];

#[test]
fn sizes() {
    assert_eq!(QVecKohon::CONNECTIONS, 528);
    let k = QVecKohon::new(QVecConfig::default(), 0);
    assert_eq!(k.memory(), Memory::Connections(528));
    // Config: 7 reals, the budget, the exploration (8), the recruitment (tag + real, 8): 48.
    assert_eq!(size_of::<QVecConfig>(), 48);
    // The map (128 weights and the 6-byte grid, padded to 8), the 400 Q values, the config,
    // the PCG state (16), the iteration counter (4) and the 16 win counters (32), padded to 8.
    assert_eq!(size_of::<SituationMap>(), 128 * 4 + 8);
    assert_eq!(
        size_of::<QVecKohon>(),
        (128 * 4 + 8 + 400 * 4 + 48 + 16 + 4 + 32usize).next_multiple_of(8)
    );
}

#[test]
fn starts_from_q_kohons_prototypes_and_zero_q() {
    let k = QVecKohon::new(QVecConfig::default(), 3);
    let literal = crate::QKohon::new(crate::QKohonConfig::default(), 3);
    for (p, w) in k.prototypes().iter().zip(literal.neurons()) {
        assert_eq!(p[..], w[..SENSORS]);
    }
    assert!(k.action_values().iter().flatten().all(|&q| q == 0.0));
    assert_eq!(k.q_values(), [0.0; NEURONS]);
    assert_eq!(k.grid(), Grid::torus(4, 4));
    assert!(k.wins().iter().all(|&w| w == 0));
}

#[test]
fn figure_48_recruits_a_neurone_for_an_unmatched_situation() {
    let mut k = QVecKohon::new(QVecConfig::novelty(), 1);
    let turn = WheelCommand::new(10, -10);
    k.learn(&experience(S, turn, Reward::Positive));
    let first = k.select(&S);
    assert_eq!(k.wins()[first], 1);
    // In one step: the prototype is the situation.
    assert_eq!(k.prototypes()[first], S);
    // A situation within the threshold (L1 0.4) is the matched neurone's: it moves with λ.
    let mut near = S;
    near[2] = 0.5;
    k.learn(&experience(near, turn, Reward::Positive));
    assert_eq!(k.wins()[first], 2);
    assert!((k.prototypes()[first][2] - (0.9 + 0.9 * (0.5 - 0.9))).abs() < 1e-6);
    // A far situation gets a neurone of its own, also in one step.
    k.learn(&experience(BEHIND, turn, Reward::Negative));
    let second = k.select(&BEHIND);
    assert_ne!(second, first);
    assert_eq!(k.prototypes()[second], BEHIND);
    assert_eq!(k.wins().iter().filter(|&&w| w > 0).count(), 2);
}

#[test]
fn only_recruited_neurones_act_once_one_is() {
    let mut k = QVecKohon::new(QVecConfig::novelty(), 2);
    k.learn(&experience(S, WheelCommand::new(10, -10), Reward::Positive));
    let only = k.select(&S);
    // Every situation, however far, goes to the one recruited neurone.
    assert_eq!(k.select(&BEHIND), only);
    assert_eq!(k.select(&[0.5; SENSORS]), only);
    // Without recruitment the untouched prototypes near 0.5 still compete.
    let mut plain = QVecKohon::new(QVecConfig::vector(), 2);
    plain.learn(&experience(S, WheelCommand::new(10, -10), Reward::Positive));
    let trained = plain.select(&S);
    assert_ne!(plain.select(&[0.5; SENSORS]), trained);
}

#[test]
fn first_situations_recruit_until_the_map_is_full() {
    let mut k = QVecKohon::new(QVecConfig::first_situations(), 4);
    for i in 0..20 {
        let mut s = S;
        s[0] = i as f32 / 20.0;
        k.learn(&experience(s, WheelCommand::STOP, Reward::Zero));
    }
    assert!(k.wins().iter().all(|&w| w > 0), "{:?}", k.wins());
}

#[test]
fn equation_1_on_the_performed_action_and_mu_over_t_on_the_neighbours() {
    let mut k = QVecKohon::new(QVecConfig::novelty(), 5);
    let turn = WheelCommand::new(10, -10);
    let a = actions::index(turn).unwrap();
    k.learn(&experience(S, turn, Reward::Positive));
    let j = k.select(&S);
    // Q ← 0 + 0.9 · (1 + 0.5 · max Q(S) − 0), max Q(S) = 0 before the update.
    assert!((k.action_values()[j][a] - 0.9).abs() < 1e-6);
    // Every other action of j is untouched.
    assert_eq!(
        k.action_values()[j].iter().filter(|&&q| q != 0.0).count(),
        1
    );
    // The four neighbours: μ/1 = 0.5 toward the new Q and toward the situation.
    for &n in &k.grid().neighbours(j) {
        assert!((k.action_values()[n][a] - 0.45).abs() < 1e-6, "neurone {n}");
        assert_eq!(k.wins()[n], 0);
    }
    // The second update: max Q(S) is now 0.9, the neighbours' rate μ/2.
    k.learn(&experience(S, turn, Reward::Positive));
    let expected = 0.9 + 0.9 * (1.0 + 0.5 * 0.9 - 0.9);
    assert!((k.action_values()[j][a] - expected).abs() < 1e-6);
    assert_eq!(k.q_values()[j], k.action_values()[j][a]);
    assert_eq!(k.command(j), Some(turn));
    let a2 = k.assess(&S, turn).unwrap();
    assert_eq!((a2.unit, a2.q_value), ((j * ACTIONS + a) as u32, expected));
}

#[test]
fn a_punished_action_is_not_what_the_neurone_proposes() {
    // The literal map's motor weights follow the last performed action whatever its reward; a
    // Q vector lowers only the punished action's entry.
    for seed in 0..10 {
        let mut k = QVecKohon::new(QVecConfig::novelty(), seed);
        let good = WheelCommand::new(10, -10);
        let bad = WheelCommand::new(10, 10);
        k.learn(&experience(S, good, Reward::Positive));
        k.learn(&experience(S, bad, Reward::Negative));
        assert_eq!(k.act(&S, false), good, "seed {seed}");
    }
}

#[test]
fn past_the_budget_prototypes_barely_move_but_q_still_learns() {
    let mut k = QVecKohon::new(QVecConfig::novelty(), 6);
    let e = experience(S, WheelCommand::new(10, -10), Reward::Positive);
    for _ in 0..QVecKohon::BUDGET {
        k.learn(&e);
    }
    let before = k.clone();
    let max = before.q_values()[before.select(&S)];
    let mut near = S;
    near[3] = 0.4;
    k.learn(&experience(
        near,
        WheelCommand::new(-10, 10),
        Reward::Negative,
    ));
    let j = k.select(&S);
    let moved: f32 = (0..SENSORS)
        .map(|i| (k.prototypes()[j][i] - before.prototypes()[j][i]).abs())
        .sum();
    assert!(moved < 0.001, "{moved}");
    let a = actions::index(WheelCommand::new(-10, 10)).unwrap();
    // β is not affected by the budget: Q ← 0 + 0.9 · (−1 + 0.5 · max Q(i')).
    assert!((k.action_values()[j][a] - 0.9 * (-1.0 + 0.5 * max)).abs() < 1e-6);
}

#[test]
fn exploration_fades_to_greedy_at_the_budget() {
    let mut k = QVecKohon::new(QVecConfig::novelty(), 7);
    let good = WheelCommand::new(10, -10);
    k.learn(&experience(S, good, Reward::Positive));
    // Early on the noise spans every rank: some explored action differs from the greedy one.
    assert!((0..50).any(|_| k.act(&S, true) != good));
    let mut late = k.clone();
    late.iterations = QVecKohon::BUDGET;
    assert!((0..50).all(|_| late.act(&S, true) == good));
}

#[test]
fn deterministic_per_seed_and_round_trips() {
    let run = |seed| {
        let mut k = QVecKohon::new(QVecConfig::default(), seed);
        for i in 0..60 {
            let s = if i % 2 == 0 { S } else { BEHIND };
            let a = k.act(&s, true);
            let r = if a.left > a.right {
                Reward::Positive
            } else {
                Reward::Negative
            };
            k.learn(&experience(s, a, r));
        }
        k
    };
    assert_eq!(run(9), run(9));
    assert_ne!(run(9), run(10));
    let k = run(9);
    let json = serde_json::to_string(&k).unwrap();
    let back: QVecKohon = serde_json::from_str(&json).unwrap();
    assert_eq!(back, k);
    assert_eq!(k.iterations(), 60);
}

#[test]
fn learns_a_rewarded_action_in_a_hundred_iterations() {
    // Obstacle in front: turning right is rewarded, anything else punished. After the budget
    // the greedy action turns right for every seed, under every candidate.
    let good = |c: WheelCommand| c.left > c.right;
    for config in [
        QVecConfig::vector(),
        QVecConfig::novelty(),
        QVecConfig::first_situations(),
    ] {
        for seed in 0..10 {
            let mut k = QVecKohon::new(config, seed);
            reward_only(&mut k, S, QVecKohon::BUDGET, good);
            let greedy = k.act(&S, false);
            assert!(good(greedy), "{config:?} seed {seed}: {greedy:?}");
            assert!(k.q_values()[k.select(&S)] > 0.0);
        }
    }
}
