//! Section 8's remedies in the simulator: a forbidden sequence is punished and the indicators
//! still count section 1.2's reinforcement; the forward reward rule takes the shuttle's
//! rewards away and leaves forward avoidance's; a reflex acts where the learner knows nothing
//! and is learned in one step.

use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::{Forbid, Remedies};
use khepera_lab::runs::train;
use khepera_sim::Arena;
use qlearn::{
    Behaviour, Braitenberg, Controller, Indicators, Learner, Manoeuvre, Reward, RewardRule,
    Situation, WheelCommand,
};

mod common;

use common::Shuttle;

fn config(seed: u64, remedies: &Remedies) -> RunConfig {
    let mut c = RunConfig::new(Arena::resolve("a4").expect("built-in arena"), seed);
    remedies.apply(&mut c).expect("no file to read");
    c
}

/// A move as the step kernel scored it: its behaviour, command and learning signal.
type Scored = (Behaviour, WheelCommand, Reward);

/// `steps` control steps of `controller`: the indicators and every move's learning signal.
fn drive(
    config: &RunConfig,
    controller: &mut dyn Controller,
    steps: u32,
) -> (Indicators, Vec<Scored>) {
    let mut session = config.session().expect("placed");
    let mut moves = Vec::new();
    for _ in 0..steps {
        let o = session.step(&mut |s| controller.decide(s));
        moves.push((o.done.behaviour, o.done.command, o.reward));
    }
    (*session.indicators(), moves)
}

/// Avoidance moves reinforced `reward`.
fn count(moves: &[Scored], reward: Reward) -> usize {
    moves
        .iter()
        .filter(|(b, _, r)| *b == Behaviour::Avoidance && *r == reward)
        .count()
}

/// 600 control steps of `controller` on `seed`, under the paper's rules and under `remedies`.
fn paper_and(
    remedies: &Remedies,
    seed: u64,
    controller: &mut dyn Controller,
) -> ((Indicators, Vec<Scored>), (Indicators, Vec<Scored>)) {
    let paper = drive(&config(seed, &Remedies::default()), controller, 600);
    (paper, drive(&config(seed, remedies), controller, 600))
}

/// Spins on the spot away from the side that senses more.
struct Spin;

impl Controller for Spin {
    fn decide(&mut self, s: &Situation) -> WheelCommand {
        let left: f32 = s[..3].iter().sum();
        let right: f32 = s[3..6].iter().sum();
        if left > right {
            WheelCommand::new(5, -5)
        } else {
            WheelCommand::new(-5, 5)
        }
    }
}

#[test]
fn the_shuttle_is_punished_when_forbidden_and_measured_as_before() {
    let forbid = Remedies {
        forbid: Forbid::Shuttle,
        ..Remedies::default()
    };
    for seed in 1..=3 {
        let ((plain, plain_moves), (forbidden, moves)) = paper_and(&forbid, seed, &mut Shuttle);
        assert_eq!(
            plain, forbidden,
            "seed {seed}: the indicators count section 1.2"
        );
        assert!(
            plain.positive > 10,
            "seed {seed}: the paper rewards the shuttle"
        );
        // Without the remedy the shuttle is never punished in a4 (it does not collide)...
        assert_eq!(count(&plain_moves, Reward::Negative), 0);
        // ... with it, exactly the avoidance moves that reverse the robot's previous move
        // (the forward behaviour's included) are.
        let reversals = moves
            .windows(2)
            .filter(|w| {
                let (before, after) = (Manoeuvre::of(w[0].1), Manoeuvre::of(w[1].1));
                w[1].0 == Behaviour::Avoidance
                    && matches!(
                        (before, after),
                        (Manoeuvre::Forward, Manoeuvre::Backward)
                            | (Manoeuvre::Backward, Manoeuvre::Forward)
                    )
            })
            .count();
        assert!(reversals > 5, "seed {seed}: the shuttle reverses");
        assert_eq!(count(&moves, Reward::Negative), reversals, "seed {seed}");
    }
}

#[test]
fn the_forward_rule_rewards_forward_avoidance_only() {
    let forward = Remedies {
        reward: RewardRule::Forward,
        ..Remedies::default()
    };
    for seed in 1..=3 {
        let ((_, paper), (_, local)) = paper_and(&forward, seed, &mut Shuttle);
        assert!(count(&paper, Reward::Positive) > 10);
        assert_eq!(
            count(&local, Reward::Positive),
            0,
            "seed {seed}: every +1 of the shuttle came from backing away"
        );
        let ((_, paper), (_, local)) = paper_and(&forward, seed, &mut Spin);
        assert!(count(&paper, Reward::Positive) > 10);
        assert_eq!(
            paper, local,
            "seed {seed}: turning away is rewarded as before"
        );
        // The Braitenberg vehicle keeps the +1s of its moves that do not back, and only those.
        let (_, paper) = drive(
            &config(seed, &Remedies::default()),
            &mut Braitenberg::default(),
            600,
        );
        let (_, local) = drive(&config(seed, &forward), &mut Braitenberg::default(), 600);
        for (p, l) in paper.iter().zip(&local) {
            let backs = i32::from(p.1.left) + i32::from(p.1.right) < 0;
            let expected = if backs && p.2 == Reward::Positive {
                Reward::Zero
            } else {
                p.2
            };
            assert_eq!(l.2, expected, "seed {seed}: {:?}", p.1);
        }
        if seed == 1 {
            // docs/REPRODUCTION.md: most of the vehicle's +1s in `a4` come from backing.
            let kept = (
                count(&paper, Reward::Positive),
                count(&local, Reward::Positive),
            );
            assert_eq!(
                kept,
                (12, 3),
                "seed 1: the vehicle's +1s, paper and forward rule"
            );
        }
    }
}

#[test]
fn a_reflex_acts_on_unknown_situations_and_is_learned() {
    let reflexes = Remedies {
        reflexes: Reflex::Braitenberg,
        ..Remedies::default()
    };
    let c = config(4, &reflexes);
    let mut learner = c.build_learner(LearnerKind::Qtable, 4, 200);
    let AnyLearner::Reflexive(r) = &learner else {
        panic!("a reflexive learner")
    };
    let obstacle: Situation = [0.0, 0.0, 0.7, 0.6, 0.0, 0.0, 0.0, 0.0];
    assert!(!learner.knows(&obstacle));
    let reflex = r.reflex(&obstacle);
    assert_eq!(learner.act(&obstacle, true), reflex);
    let result = train(
        &c,
        &mut learner,
        &TrainConfig {
            iterations: 200,
            test_moves: 50,
            ..TrainConfig::default()
        },
        &mut (),
    )
    .expect("trained");
    // Every unknown situation met was associated in one step: more updates than moves.
    assert!(result.updates > 200, "{} updates", result.updates);
    // The model file holds the table alone, as a tabula-rasa learner's.
    let bytes = learner.to_bytes().unwrap();
    assert_eq!(
        AnyLearner::from_bytes(&bytes).unwrap().kind(),
        LearnerKind::Qtable
    );
    // Without the reflex, the same learner's first moves are its own random greedy choices.
    let plain = config(4, &Remedies::default()).build_learner(LearnerKind::Qtable, 4, 200);
    assert!(matches!(plain, AnyLearner::Qtable(_)));
}

/// The reflex's share of a test counts the moves it chose: a learner that learned nothing
/// leaves it every test move, and tested alone it leaves it none.
#[test]
fn the_reflexs_share_counts_the_moves_it_chose() {
    let remedies = Remedies {
        reflexes: Reflex::Braitenberg,
        ..Remedies::default()
    };
    let mut base = config(4, &remedies);
    base.test_arena = Some(Arena::resolve("maze").expect("built-in arena"));
    let moves = |iterations| TrainConfig {
        iterations,
        test_moves: 150,
        ..TrainConfig::default()
    };
    let mut fresh = base.build_learner(LearnerKind::Qtable, 4, 1);
    let r = train(&base, &mut fresh, &moves(1), &mut ()).expect("trains");
    // One learned situation of the 256: nearly every test move is the reflex's.
    let share = r.test.reflex_share().expect("a reflex");
    assert!(share > 0.9, "{share}");
    assert_eq!(r.test.reflex_moves.unwrap() as f32 / 150.0, share);
    let mut trained = base.build_learner(LearnerKind::Qtable, 4, 100);
    let learned = train(&base, &mut trained, &moves(100), &mut ()).expect("trains");
    let learned_share = learned.test.reflex_share().unwrap();
    // After 100 learning moves the table knows part of what the test meets: the reflex chose
    // some moves, fewer than for the fresh table.
    assert!(
        learned_share > 0.0 && learned_share < share,
        "{learned_share} vs {share}"
    );
    // Tested alone: no move is the reflex's, and the test (where the reflex chose some moves)
    // is another one.
    base.test_reflex = false;
    let mut alone = base.build_learner(LearnerKind::Qtable, 4, 100);
    let alone = train(&base, &mut alone, &moves(100), &mut ()).expect("trains");
    assert_eq!(alone.test.reflex_moves, Some(0));
    assert_eq!(alone.learning, learned.learning, "the same learning");
    assert_ne!(alone.test.indicators, learned.test.indicators);
    // Without a reflex nothing is counted.
    let mut plain = config(4, &Remedies::default()).build_learner(LearnerKind::Qtable, 4, 1);
    let r = train(
        &config(4, &Remedies::default()),
        &mut plain,
        &moves(1),
        &mut (),
    )
    .unwrap();
    assert_eq!(r.test.reflex_moves, None);
}
