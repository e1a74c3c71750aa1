//! Every neural learner survives a serde round trip mid-training, and resumes identically.

use qlearn::mlp::{CompetitiveConfig, CompetitiveMlp, Qcon, QconConfig};
use qlearn::{Experience, Learner, Reward, Situation};
use som::{Grid, QKohon, QKohonConfig, Som};

const S: Situation = [0.0, 0.1, 0.9, 0.8, 0.1, 0.0, 0.3, 0.0];

/// Trains `learner` a little, round-trips it through JSON, and checks that the copy is equal
/// and acts and learns exactly as the original from then on.
fn round_trip<L>(mut learner: L)
where
    L: Learner + PartialEq + core::fmt::Debug + serde::Serialize + serde::de::DeserializeOwned,
{
    let step = |l: &mut L, i: u32| {
        let action = l.act(&S, true);
        let reward = [Reward::Positive, Reward::Zero, Reward::Negative][i as usize % 3];
        l.learn(&Experience {
            situation: S,
            action,
            reward,
            next: S,
        });
        action
    };
    for i in 0..10 {
        step(&mut learner, i);
    }
    let json = serde_json::to_string(&learner).unwrap();
    let mut copy: L = serde_json::from_str(&json).unwrap();
    assert_eq!(copy, learner);
    for i in 0..10 {
        assert_eq!(step(&mut copy, i), step(&mut learner, i));
    }
    assert_eq!(copy, learner);
}

#[test]
fn learners_round_trip() {
    round_trip(QKohon::new(QKohonConfig::default(), 1));
    round_trip(CompetitiveMlp::new(CompetitiveConfig::default(), 2));
    round_trip(Qcon::new(QconConfig::default(), 3));
}

#[test]
fn configs_reject_unknown_fields() {
    let mut v = serde_json::to_value(QKohonConfig::default()).unwrap();
    v["lamda"] = 0.5.into();
    assert!(serde_json::from_value::<QKohonConfig>(v).is_err());
    let mut v = serde_json::to_value(CompetitiveConfig::default()).unwrap();
    v["rate"] = 0.5.into();
    assert!(serde_json::from_value::<CompetitiveConfig>(v).is_err());
    let mut v = serde_json::to_value(QconConfig::default()).unwrap();
    v["hidden"] = 8.into();
    assert!(serde_json::from_value::<QconConfig>(v).is_err());
}

#[test]
fn a_map_whose_grid_does_not_fit_is_rejected() {
    let map = Som::<2, 4>::new([[0.0; 2]; 4], Grid::torus(2, 2)).unwrap();
    let mut v = serde_json::to_value(map).unwrap();
    v["grid"]["rows"] = 3.into();
    let err = serde_json::from_value::<Som<2, 4>>(v).unwrap_err();
    assert!(err.to_string().contains("does not hold"), "{err}");
}

#[test]
fn q_kohon_names_its_layout_and_rejects_another() {
    let k = QKohon::new(QKohonConfig::default(), 1);
    let mut v = serde_json::to_value(&k).unwrap();
    assert_eq!(v["layout"], 3);
    // Layout 2 held the section 6.2 reading options in the configuration: such a model is
    // refused with a message saying what to do, not misread.
    v["layout"] = 2.into();
    let err = serde_json::from_value::<QKohon>(v).unwrap_err();
    assert!(err.to_string().contains("layout 2"), "{err}");
    assert!(err.to_string().contains("trained again"), "{err}");
}
