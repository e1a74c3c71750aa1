//! The learners as the firmware would hold them, built with the paper's parameters (as
//! `khepera_lab::learners::LearnerKind::build` does, without its std side).
#![no_std]

use qlearn::mlp::{CompetitiveConfig, QconConfig};
use qlearn::tabular::{
    ClusteringConfig, DynaQConfig, HammingConfig, QTableConfig,
};
use som::{QKohonConfig, QVecConfig};

/// Exploration horizon of every learner built here.
pub const HORIZON: u32 = 1_000;

/// Calls `$m!(name, Type, constructor)` for every learner.
#[macro_export]
macro_rules! for_each_learner {
    ($m:ident) => {
        $m!(qtable, $crate::QTable, $crate::qtable);
        $m!(hamming1, $crate::Hamming, $crate::hamming1);
        $m!(hamming2, $crate::Hamming, $crate::hamming2);
        $m!(cluster, $crate::Clustering, $crate::cluster);
        $m!(dyna, $crate::DynaQ, $crate::dyna);
        $m!(qcon, $crate::Qcon, $crate::qcon);
        $m!(mlp, $crate::CompetitiveMlp, $crate::mlp);
        $m!(som, $crate::QKohon, $crate::som);
        $m!(som_qvec, $crate::QVecKohon, $crate::som_qvec);
    };
}

pub use qlearn::{Experience, Learner, Reward, Situation, WheelCommand};
pub use qlearn::mlp::{CompetitiveMlp, Qcon};
pub use qlearn::tabular::{Clustering, DynaQ, Hamming, QTable};
pub use som::{QKohon, QVecKohon};


/// Look-up-table Q-learning.
pub fn qtable(seed: u64) -> QTable {
    let mut c = QTableConfig::default();
    c.exploration.horizon = HORIZON;
    QTable::new(c, seed)
}

fn hamming(seed: u64, radius: u8) -> Hamming {
    let mut c = HammingConfig::default();
    c.exploration.horizon = HORIZON;
    c.radius = radius;
    Hamming::new(c, seed)
}

/// Hamming generalisation, distance 1.
pub fn hamming1(seed: u64) -> Hamming {
    hamming(seed, 1)
}

/// Hamming generalisation, distance 2.
pub fn hamming2(seed: u64) -> Hamming {
    hamming(seed, 2)
}

/// Statistical clustering.
pub fn cluster(seed: u64) -> Clustering {
    let mut c = ClusteringConfig::default();
    c.exploration.horizon = HORIZON;
    Clustering::new(c, seed)
}

/// Dyna-Q.
pub fn dyna(seed: u64) -> DynaQ {
    let mut c = DynaQConfig::default();
    c.exploration.horizon = HORIZON;
    DynaQ::new(c, seed)
}

/// QCON.
pub fn qcon(seed: u64) -> Qcon {
    let mut c = QconConfig::default();
    c.exploration.horizon = HORIZON;
    Qcon::new(c, seed)
}

/// The competitive multilayer perceptron.
pub fn mlp(seed: u64) -> CompetitiveMlp {
    let mut c = CompetitiveConfig::default();
    c.exploration.horizon = HORIZON;
    CompetitiveMlp::new(c, seed)
}

/// Q-KOHON.
pub fn som(seed: u64) -> QKohon {
    let mut c = QKohonConfig::default();
    c.exploration.horizon = HORIZON;
    QKohon::new(c, seed)
}

/// som-qvec, the Q-KOHON variant with a Q per action in each neurone.
pub fn som_qvec(seed: u64) -> QVecKohon {
    let mut c = QVecConfig::default();
    c.exploration.horizon = HORIZON;
    QVecKohon::new(c, seed)
}

/// A fixed pseudo-random sensor vector for step `i` (xorshift; no float division by zero).
pub fn situation(i: u32) -> Situation {
    let mut x = i.wrapping_mul(0x9E37_79B9) | 1;
    core::array::from_fn(|_| {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        (x >> 8) as f32 / (1u32 << 24) as f32
    })
}

/// One decision and (when `learn`) one update, as the control loop makes them.
pub fn step<L: Learner>(l: &mut L, i: u32, learn: bool) -> WheelCommand {
    let s = situation(i);
    let action = l.act(&s, true);
    if learn {
        let reward = match i % 3 {
            0 => Reward::Negative,
            1 => Reward::Zero,
            _ => Reward::Positive,
        };
        l.learn(&Experience { situation: s, action, reward, next: situation(i + 1) });
    }
    action
}
