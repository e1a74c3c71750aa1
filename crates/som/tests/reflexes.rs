//! Figure 48 on the maps: a Braitenberg reflex acts where no neurone matches the situation, and
//! is learned in one step.

use qlearn::{Braitenberg, Experience, Learner, Reflexes, Reward, Situation};
use som::{QKohon, QKohonConfig, QVecConfig, QVecKohon};

const LEFT: Situation = [0.9, 0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
const RIGHT: Situation = [0.0, 0.0, 0.0, 0.0, 0.6, 0.9, 0.0, 0.0];

fn check<L: Learner>(learner: L) {
    let mut l = Reflexes::new(learner, Braitenberg::default());
    assert!(
        !l.knows(&LEFT),
        "fresh prototypes lie far from an obstacle's readings"
    );
    let reflex = l.reflex(&LEFT);
    for _ in 0..10 {
        assert_eq!(l.act(&LEFT, true), reflex);
    }
    let updates = l.learn(&Experience {
        situation: LEFT,
        action: reflex,
        reward: Reward::Positive,
        next: [0.0; 8],
    });
    assert_eq!(updates, 2, "the association and the move");
    assert!(l.knows(&LEFT));
    assert!(!l.knows(&RIGHT));
    assert_eq!(
        l.act(&LEFT, false),
        reflex,
        "the map now proposes the reflex itself"
    );
    assert_eq!(l.act(&RIGHT, false), l.reflex(&RIGHT));
}

#[test]
fn q_kohon_starts_from_the_reflex() {
    check(QKohon::new(QKohonConfig::default(), 4));
}

#[test]
fn som_qvec_starts_from_the_reflex() {
    check(QVecKohon::new(QVecConfig::default(), 4));
}
