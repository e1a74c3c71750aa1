//! The settings' defaults are the configurations the commands built before them, key by key;
//! an unknown field is refused and a range error names its field.

use khepera_sim::{Arena, SimConfig};
use qlearn::tabular::Spread;

use super::*;
use crate::compare::{CompareConfig, CriterionConfig, Horizon};
use crate::experiment::{RunConfig, TrainConfig};
use crate::learners::LearnerKind;
use crate::readings::Readings;
use crate::recipe::Recipe;

fn a4() -> Arena {
    Arena::resolve("a4").unwrap()
}

/// The Python package's and the command line's defaults, written out as they were before the
/// settings types.
#[test]
fn compare_defaults_are_the_comparison_of_before() {
    let setup = CompareSettings::default().resolve().unwrap();
    let config = CompareConfig {
        criterion: CriterionConfig {
            every: 50,
            test_moves: 50,
            max_collisions: 0.02,
            min_positive: 0.05,
            min_travel: 0.5,
        },
        budget: 5000,
        horizon: Horizon::Paper,
        max_steps_per_move: 50,
        seconds_per_move: 0.4,
        keep_details: true,
    };
    assert_eq!(setup.config, config);
    assert_eq!(setup.seeds, (1..31).collect::<Vec<u64>>());
    let mut base = RunConfig::new(a4(), 1);
    base.sim = SimConfig::default();
    base.readings = Readings::default();
    Recipe::Paper.settings().apply(&mut base).unwrap();
    assert_eq!(format!("{:?}", setup.base), format!("{base:?}"));
    assert!(setup.recipe.is_paper());
}

#[test]
fn judge_defaults_are_the_test_of_before() {
    let setup = JudgeSettings::default().resolve().unwrap();
    assert_eq!(setup.config, CompareConfig::default());
    assert_eq!(setup.seed, 1);
    assert_eq!(
        format!("{:?}", setup.base),
        format!("{:?}", RunConfig::new(a4(), 1))
    );
}

#[test]
fn run_and_train_defaults_are_the_runs_of_before() {
    let settings = RunSettings::default();
    let setup = settings.resolve().unwrap();
    assert_eq!(setup.seeds, vec![0, 1, 2, 3, 4]);
    assert_eq!(settings.steps, 1000);
    assert!(!setup.base.record_trace);
    assert_eq!(
        format!("{:?}", setup.base),
        format!("{:?}", RunConfig::new(a4(), 0))
    );
    for kind in LearnerKind::ALL {
        let train = settings.train.resolve(kind).unwrap();
        let before = TrainConfig {
            iterations: kind.paper_budget(),
            test_moves: 300,
            max_steps_per_move: 50,
        };
        assert_eq!(train, before, "{}", kind.name());
    }
}

#[test]
fn keywords_deserialise_into_their_fields() {
    let s: CompareSettings = serde_json::from_str(
        r#"{"cluster_spread": "share", "horizon": "budget", "runs": 3, "min_travel": 0,
            "recipe": "forward", "reward": "forward", "wheel_noise": 0.1}"#,
    )
    .unwrap();
    assert_eq!(s.readings.cluster_spread, Spread::Share);
    assert_eq!(s.horizon, Horizon::Budget);
    assert_eq!(s.runs, 3);
    assert_eq!(s.criterion.min_travel, 0.0);
    let setup = s.resolve().unwrap();
    assert_eq!(setup.base.readings.cluster_spread, Spread::Share);
    assert_eq!(setup.base.sim.drive.speed_noise, 0.1);
    // The reward given replaces the recipe's; the recipe's other remedies stay.
    let r = &setup.recipe.remedies;
    assert_eq!(r.reward, qlearn::RewardRule::Forward);
    assert_eq!(r.reflexes, crate::reflex::Reflex::Braitenberg);
    assert_eq!(r.forbid, crate::remedy::Forbid::Shuttle);
}

#[test]
fn an_unknown_field_is_refused_by_name() {
    for json in [
        r#"{"cluster_sprad": "share"}"#,
        r#"{"arena": "maze", "cluster_sprad": 1}"#,
    ] {
        let e = serde_json::from_str::<CompareSettings>(json).unwrap_err();
        assert!(e.to_string().contains("cluster_sprad"), "{e}");
        let e = serde_json::from_str::<RunSettings>(json).unwrap_err();
        assert!(e.to_string().contains("cluster_sprad"), "{e}");
    }
    // A field of another command is unknown here.
    let e = serde_json::from_str::<RunSettings>(r#"{"runs": 2}"#).unwrap_err();
    assert!(e.to_string().contains("runs"), "{e}");
    let e = serde_json::from_str::<JudgeSettings>(r#"{"every": 3}"#).unwrap_err();
    assert!(e.to_string().contains("every"), "{e}");
}

#[test]
fn a_setting_out_of_range_is_named() {
    let field = |s: &CompareSettings| s.validate().unwrap_err().field;
    let with = |f: fn(&mut CompareSettings)| {
        let mut s = CompareSettings::default();
        f(&mut s);
        s
    };
    assert_eq!(field(&with(|s| s.runs = 0)), "runs");
    assert_eq!(field(&with(|s| s.runs = 10_001)), "runs");
    assert_eq!(field(&with(|s| s.seed = u64::MAX)), "seed");
    assert_eq!(field(&with(|s| s.every = 0)), "every");
    assert_eq!(field(&with(|s| s.budget = 0)), "budget");
    assert_eq!(field(&with(|s| s.criterion.min_travel = 2.0)), "min_travel");
    assert_eq!(
        field(&with(|s| s.criterion.max_collisions = -0.1)),
        "max_collisions"
    );
    assert_eq!(
        field(&with(|s| s.seconds_per_move = 0.0)),
        "seconds_per_move"
    );
    assert_eq!(
        field(&with(|s| s.sim.wheel_noise = Some(1.5))),
        "wheel_noise"
    );
    assert_eq!(
        field(&with(|s| s.sim.sensor_offset_noise = Some(-0.1))),
        "sensor_offset_noise"
    );
    let e = with(|s| s.criterion.test_moves = 0).resolve().unwrap_err();
    assert!(e.to_string().contains("`test_moves`"), "{e}");
    let run = RunSettings {
        seeds: Some(Vec::new()),
        ..RunSettings::default()
    };
    assert_eq!(run.validate().unwrap_err().field, "seeds");
}

#[test]
fn learner_train_defaults_are_the_training_of_before() {
    let trainee = Trainee {
        kind: LearnerKind::Dyna,
        seed: 7,
        robot: khepera_sim::RobotModel::Epuck,
        recipe: Recipe::Paper,
    };
    let setup = LearnerTrainSettings::default().resolve(trainee).unwrap();
    let mut before = RunConfig::new(a4(), 7);
    before.readings.robot = khepera_sim::RobotModel::Epuck;
    before.sim = khepera_sim::RobotModel::Epuck.sim_config();
    before.reward = crate::remedy::Remedies::default()
        .reward(qlearn::RewardConfig::default())
        .unwrap();
    assert_eq!(format!("{:?}", setup.config), format!("{before:?}"));
    let train = TrainConfig {
        iterations: LearnerKind::Dyna.paper_budget(),
        test_moves: 300,
        max_steps_per_move: 50,
    };
    assert_eq!(setup.train, train);
    // The learner's recipe gives the reward rule unless the settings name another.
    let forward = Trainee {
        recipe: Recipe::Forward,
        ..trainee
    };
    let setup = LearnerTrainSettings::default().resolve(forward).unwrap();
    assert_eq!(setup.config.reward.rule, qlearn::RewardRule::ForwardEscape);
    assert_eq!(setup.config.reflexes, crate::reflex::Reflex::None);
    let paper = LearnerTrainSettings {
        recipe: Some(Recipe::Paper),
        seed: Some(9),
        ..LearnerTrainSettings::default()
    };
    let setup = paper.resolve(forward).unwrap();
    assert_eq!(setup.config.reward.rule, qlearn::RewardRule::Paper);
    assert_eq!(setup.config.seed, 9);
}

#[test]
fn learner_defaults_are_the_learner_of_before() {
    let s = LearnerSettings::default();
    assert_eq!(s.readings(), Readings::default());
    assert!(s.recipe().is_paper());
    let forward: LearnerSettings =
        serde_json::from_str(r#"{"recipe": "forward", "reflexes": "none"}"#).unwrap();
    // The reflex given replaces the recipe's, even tabula rasa.
    assert_eq!(
        forward.recipe().remedies.reflexes,
        crate::reflex::Reflex::None
    );
    let e = serde_json::from_str::<LearnerSettings>(r#"{"forbid": "none"}"#).unwrap_err();
    assert!(e.to_string().contains("forbid"), "{e}");
}

#[test]
fn seeds_up_to_the_top_of_the_range() {
    assert_eq!(
        super::seeds(u64::MAX - 1, 2).unwrap(),
        [u64::MAX - 1, u64::MAX]
    );
    assert_eq!(super::seeds(u64::MAX, 1).unwrap(), [u64::MAX]);
    let err = super::seeds(u64::MAX, 2).unwrap_err();
    assert_eq!(err.field, "seed");
    assert!(err.reason.contains("at most 18446744073709551614"), "{err}");
}
