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

/// Calls `$m!(name, "name", "feature", Type, constructor)` for every learner, its cargo feature named.
#[macro_export]
macro_rules! for_each_learner {
    ($m:ident) => {
        $m!(qtable, "qtable", $crate::QTable, $crate::qtable);
        $m!(hamming1, "hamming1", $crate::Hamming, $crate::hamming1);
        $m!(hamming2, "hamming2", $crate::Hamming, $crate::hamming2);
        $m!(cluster, "cluster", $crate::Clustering, $crate::cluster);
        $m!(dyna, "dyna", $crate::DynaQ, $crate::dyna);
        $m!(qcon, "qcon", $crate::Qcon, $crate::qcon);
        $m!(mlp, "mlp", $crate::CompetitiveMlp, $crate::mlp);
        $m!(som, "som", $crate::QKohon, $crate::som);
        $m!(som_qvec, "som_qvec", $crate::QVecKohon, $crate::som_qvec);
    };
}

pub use qlearn::{Experience, Learner, Reward, Situation, WheelCommand};
pub use qlearn::mlp::{CompetitiveMlp, Qcon};
pub use qlearn::tabular::{Clustering, DynaQ, Hamming, QTable};
pub use som::{QKohon, QVecKohon};


/// Defines `pub fn name(seed) -> Learner`: the learner with its configuration's defaults but
/// the exploration horizon [`HORIZON`].
macro_rules! with_horizon {
    ($($(#[$doc:meta])* $name:ident: $learner:ident($config:ident);)*) => {
        $(
            $(#[$doc])*
            pub fn $name(seed: u64) -> $learner {
                let mut c = $config::default();
                c.exploration.horizon = HORIZON;
                $learner::new(c, seed)
            }
        )*
    };
}

with_horizon! {
    /// Look-up-table Q-learning.
    qtable: QTable(QTableConfig);
    /// Statistical clustering.
    cluster: Clustering(ClusteringConfig);
    /// Dyna-Q.
    dyna: DynaQ(DynaQConfig);
    /// QCON.
    qcon: Qcon(QconConfig);
    /// The competitive multilayer perceptron.
    mlp: CompetitiveMlp(CompetitiveConfig);
    /// Q-KOHON.
    som: QKohon(QKohonConfig);
    /// som-qvec, the Q-KOHON variant with a Q per action in each neurone.
    som_qvec: QVecKohon(QVecConfig);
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
