//! Q-learning with statistical clustering, as the paper implements it (section 3.3).

use serde::{Deserialize, Serialize};

use super::coding::BACK_BITS;
use super::coding::SITUATIONS;
use super::motion::{Motion, MotionRule};
use super::table::{QTableConfig, Table, table_learner_methods, table_part};
use crate::command::WheelCommand;
use crate::error::ConfigError;
use crate::exploration::Exploration;
use crate::learner::{Assessment, Experience, Learner, Memory};
use crate::situation::{SENSORS, Situation};

/// The parameters of [`Clustering`]. The defaults are the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusteringConfig {
    /// Learning rate β of equation 1. Paper: 0.9.
    pub beta: f32,
    /// Discount γ of equation 1. Paper: 0.5.
    pub gamma: f32,
    /// Exploration on the speed ranks, as for [`super::QTable`]. Default: half-width 2.5
    /// ranks fading to 0 at 2,000 iterations, the paper's budget here (figures 20, 21).
    pub exploration: Exploration,
    /// Which situations a forward action's cluster holds. Default: [`ForwardCluster::OneFewer`].
    #[serde(default)]
    pub forward: ForwardCluster,
    /// Which actions count as forwards, backwards or rotations. Default:
    /// [`MotionRule::WheelSigns`].
    #[serde(default)]
    pub motion: MotionRule,
    /// How the move's reinforcement reaches the other members. Default: [`Spread::Target`].
    #[serde(default)]
    pub spread: Spread,
}

/// How a move updates the members of its cluster besides the world situation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spread {
    /// Each member moves toward the world situation's equation-1 target, by β, from its own Q
    /// (figure 19: each `Q(a2, i_k)` "is updated"), as Hamming's members do.
    #[default]
    Target,
    /// Each member takes the world situation's updated Q: the cluster holds one value (the
    /// statistical clustering of Mahadevan and Connell, where a cluster carries the Q).
    Share,
}

/// Which situations a forward action's cluster holds, besides the world situation ("each
/// forwards action associated with situations involving less obstacles than the present
/// situation is a cluster (a Hamming distance of 1 is used)").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForwardCluster {
    /// Every code with one set bit of the present one cleared: the parenthesis bounds the
    /// distance between members. At most 8 members.
    #[default]
    OneFewer,
    /// Every code whose set bits are a strict subset of the present one's ("less obstacles",
    /// any number fewer). Up to 255 members.
    AllFewer,
}

impl Default for ClusteringConfig {
    fn default() -> Self {
        let q = QTableConfig::paper(2_000);
        Self {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            forward: ForwardCluster::OneFewer,
            motion: MotionRule::WheelSigns,
            spread: Spread::Target,
        }
    }
}

impl ClusteringConfig {
    /// Checks the table's part ([`QTableConfig::validate`]). The cluster rules are within
    /// bounds whatever they are: a cluster never holds more than the 256 situation codes
    /// ([`super::SITUATIONS`]), so a move makes at most 256 updates of one entry each.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.table().validate()
    }

    table_part!();
}

/// The situation codes a move updates: the world situation first, then the rest of its
/// cluster. At most 1 + 8 codes by default, every code with [`ForwardCluster::AllFewer`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cluster {
    codes: [u8; SITUATIONS],
    len: u16,
}

impl Cluster {
    /// The cluster of action index `action` around situation code `code`, by the default rules
    /// ([`ForwardCluster::OneFewer`], [`MotionRule::WheelSigns`]):
    ///
    /// - a forward action: `code` and every code with one obstacle fewer, i.e. one set bit of
    ///   `code` cleared ("each forwards action associated with situations involving less
    ///   obstacles than the present situation is a cluster (a Hamming distance of 1 is
    ///   used)");
    /// - a backward action: `code` and every code at Hamming distance 1 from it with both back
    ///   bits clear ("each backwards action associated with situations with no obstacles
    ///   behind is a cluster (a Hamming distance of 1 is used)");
    /// - a rotation or the stop: `code` alone ("it is not legitimate to have cluster
    ///   associated with rotational actions"; the stop is neither forwards nor backwards).
    ///
    /// The world situation is always updated, as in plain Q-learning, even when it has
    /// obstacles behind and the action is backward.
    pub fn of(code: u8, action: usize) -> Self {
        Self::with(
            code,
            action,
            ForwardCluster::OneFewer,
            MotionRule::WheelSigns,
        )
    }

    /// The cluster of action index `action` around `code` under the given rules. With
    /// [`ForwardCluster::AllFewer`] a forward action's members are every strict subset of
    /// `code`'s obstacles; the backward and rotation rules are those of [`Cluster::of`].
    pub fn with(code: u8, action: usize, forward: ForwardCluster, rule: MotionRule) -> Self {
        let mut cluster = Self {
            codes: [code; SITUATIONS],
            len: 1,
        };
        let motion = rule.motion(action);
        if motion == Motion::Forward && forward == ForwardCluster::AllFewer {
            // Every strict subset of `code`'s bits, largest first.
            let mut subset = code;
            while subset != 0 {
                subset = (subset - 1) & code;
                cluster.push(subset);
            }
            return cluster;
        }
        for bit in (0..SENSORS).map(|k| 1u8 << k) {
            let member = code ^ bit;
            let joins = match motion {
                Motion::Forward => code & bit != 0,
                Motion::Backward => member & BACK_BITS == 0,
                Motion::Rotation | Motion::Stop => false,
            };
            if joins {
                cluster.push(member);
            }
        }
        cluster
    }

    fn push(&mut self, member: u8) {
        if let Some(slot) = self.codes.get_mut(usize::from(self.len)) {
            *slot = member;
            self.len += 1;
        }
    }

    /// The member codes, the world situation first.
    pub fn codes(&self) -> &[u8] {
        self.codes
            .get(..usize::from(self.len))
            .unwrap_or(&self.codes)
    }
}

/// Q-learning generalising within hand-made clusters: a move updates the performed action in
/// every situation of its [`Cluster`].
///
/// As for [`super::Hamming`], every member `j` gets the equation-1 update
/// `Q(j,a) += β·(r + γ·max_a' Q(i',a') - Q(j,a))` with the move's reward and next situation,
/// the target computed once before the sweep ("all situations that appear in the same cluster
/// are updated together"). Each member counts as one learning update. The paper's budget is
/// 2,000 moves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clustering {
    table: Table,
    forward: ForwardCluster,
    motion: MotionRule,
    spread: Spread,
}

impl Clustering {
    /// A fresh learner; `seed` drives its tie-breaking and exploration.
    pub fn new(config: ClusteringConfig, seed: u64) -> Self {
        Self {
            table: Table::new(config.table(), seed),
            forward: config.forward,
            motion: config.motion,
            spread: config.spread,
        }
    }

    /// The configuration it was built with.
    pub fn config(&self) -> ClusteringConfig {
        let q = self.table.config();
        ClusteringConfig {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            forward: self.forward,
            motion: self.motion,
            spread: self.spread,
        }
    }

    /// Updates the entries the move from situation `code` by `action` to `next` reaches (of
    /// `experience`); the number of updates.
    fn update_move(&mut self, code: u8, action: usize, next: u8, experience: &Experience) -> u32 {
        let target = self.table.target(experience.reward.value(), next);
        let cluster = Cluster::with(code, action, self.forward, self.motion);
        match self.spread {
            Spread::Target => {
                for &member in cluster.codes() {
                    self.table.move_towards(member, action, target);
                }
            }
            Spread::Share => {
                self.table.move_towards(code, action, target);
                let q = self.table.q(code, action);
                for &member in cluster.codes().iter().skip(1) {
                    self.table.set(member, action, q);
                }
            }
        }
        cluster.codes().len() as u32
    }

    /// The look-up table, for inspection.
    pub fn table(&self) -> &Table {
        &self.table
    }
}

impl Learner for Clustering {
    table_learner_methods!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions;
    use crate::reward::Reward;

    fn action(left: i16, right: i16) -> usize {
        actions::index(WheelCommand::new(left, right)).expect("a grid action")
    }

    /// `l` learns a full-speed forward move from `situation` with `reward`, into a clear
    /// situation; the number of updates.
    fn learn_forward(l: &mut Clustering, situation: Situation, reward: Reward) -> u32 {
        l.learn(&Experience {
            situation,
            action: WheelCommand::new(10, 10),
            reward,
            next: [0.0; 8],
        })
    }

    fn sorted9(c: Cluster) -> ([u8; 8], usize) {
        let mut out = [0; 8];
        out[..c.codes().len()].copy_from_slice(c.codes());
        out.sort_unstable();
        (out, c.codes().len())
    }

    fn sorted(c: Cluster) -> ([u8; 9], usize) {
        let mut out = [0; 9];
        out[..c.codes().len()].copy_from_slice(c.codes());
        out[..c.codes().len()].sort_unstable();
        (out, c.codes().len())
    }

    #[test]
    fn size_is_pinned() {
        // The table, 25,640 (see QTable), and the three one-byte rules, padded to the table's
        // 8-byte alignment.
        assert_eq!(size_of::<Clustering>(), 25_648);
    }

    #[test]
    fn forward_cluster_has_one_obstacle_fewer() {
        // Sensors 3, 4 and 8 (indices 2, 3, 7).
        let c = Cluster::of(0b1000_1100, action(10, 10));
        assert_eq!(c.codes()[0], 0b1000_1100);
        assert_eq!(
            sorted(c),
            (
                [
                    0b0000_1100,
                    0b1000_0100,
                    0b1000_1000,
                    0b1000_1100,
                    0,
                    0,
                    0,
                    0,
                    0
                ],
                4
            )
        );
        // A pivot forwards is forwards too; one obstacle: the cluster reaches "nothing".
        assert_eq!(
            sorted(Cluster::of(0b0000_0001, action(10, 0))),
            ([0, 1, 0, 0, 0, 0, 0, 0, 0], 2)
        );
        assert_eq!(Cluster::of(0xFF, action(5, 10)).codes().len(), 9);
    }

    #[test]
    fn backward_cluster_has_nothing_behind() {
        // Nothing behind: the 6 front bits may flip either way, the back ones may not.
        let c = Cluster::of(0b0000_0110, action(-10, -10));
        assert_eq!(
            sorted(c),
            (
                [
                    0b0000_0010,
                    0b0000_0100,
                    0b0000_0110,
                    0b0000_0111,
                    0b0000_1110,
                    0b0001_0110,
                    0b0010_0110,
                    0,
                    0
                ],
                7
            )
        );
        // One obstacle behind: only clearing it gives a situation with nothing behind.
        assert_eq!(
            sorted(Cluster::of(0b0100_0001, action(0, -5))),
            ([0b0000_0001, 0b0100_0001, 0, 0, 0, 0, 0, 0, 0], 2)
        );
        // Both back sensors: no neighbour has nothing behind.
        assert_eq!(
            Cluster::of(0b1100_0000, action(-5, -5)).codes(),
            &[0b1100_0000]
        );
    }

    #[test]
    fn no_cluster_for_rotations_and_stop() {
        for a in [action(10, -10), action(-5, 10), action(0, 0)] {
            assert_eq!(Cluster::of(0b0011_1100, a).codes(), &[0b0011_1100]);
        }
    }

    #[test]
    fn learning_updates_the_cluster() {
        let mut l = Clustering::new(ClusteringConfig::default(), 4);
        let s = [0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0]; // 0b1100
        let n = learn_forward(&mut l, s, Reward::Positive);
        assert_eq!(n, 3);
        assert_eq!(l.config(), ClusteringConfig::default());
        let a = action(10, 10);
        for code in [0b1100, 0b0100, 0b1000] {
            assert_eq!(l.table().q(code, a), 0.9);
        }
        assert_eq!(l.table().non_null(), 3);
        let n = l.learn(&Experience {
            situation: s,
            action: WheelCommand::new(-10, 10),
            reward: Reward::Negative,
            next: s,
        });
        assert_eq!(n, 1);
        assert_eq!(l.iterations(), 2);
        assert_eq!(l.table().non_null(), 4);
    }

    #[test]
    fn all_fewer_holds_every_subset() {
        let fwd = action(10, 10);
        let c = Cluster::with(
            0b1000_1100,
            fwd,
            ForwardCluster::AllFewer,
            MotionRule::WheelSigns,
        );
        assert_eq!(c.codes()[0], 0b1000_1100);
        let (codes, len) = sorted9(c);
        assert_eq!(len, 8);
        assert_eq!(
            codes,
            [
                0,
                0b100,
                0b1000,
                0b1100,
                0b1000_0000,
                0b1000_0100,
                0b1000_1000,
                0b1000_1100
            ]
        );
        let all = Cluster::with(0xFF, fwd, ForwardCluster::AllFewer, MotionRule::WheelSigns);
        assert_eq!(all.codes().len(), SITUATIONS);
        // Only forward clusters change; one obstacle: the same as one-fewer.
        let back = action(-10, -10);
        assert_eq!(
            Cluster::with(
                0b110,
                back,
                ForwardCluster::AllFewer,
                MotionRule::WheelSigns
            ),
            Cluster::of(0b110, back)
        );
        assert_eq!(
            sorted(Cluster::with(
                1,
                fwd,
                ForwardCluster::AllFewer,
                MotionRule::WheelSigns
            )),
            sorted(Cluster::of(1, fwd))
        );
    }

    #[test]
    fn net_translation_gives_drifting_rotations_a_cluster() {
        let drift = action(10, -5);
        assert_eq!(Cluster::of(0b1100, drift).codes(), &[0b1100]);
        let c = Cluster::with(
            0b1100,
            drift,
            ForwardCluster::OneFewer,
            MotionRule::NetTranslation,
        );
        assert_eq!(sorted(c), sorted(Cluster::of(0b1100, action(10, 10))));
        let spin = action(10, -10);
        let c = Cluster::with(
            0b1100,
            spin,
            ForwardCluster::OneFewer,
            MotionRule::NetTranslation,
        );
        assert_eq!(c.codes(), &[0b1100]);
    }

    #[test]
    fn the_rules_reach_the_learner() {
        let config = ClusteringConfig {
            forward: ForwardCluster::AllFewer,
            ..ClusteringConfig::default()
        };
        let mut l = Clustering::new(config, 4);
        let s = [0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.5]; // 0b1000_1100
        let n = learn_forward(&mut l, s, Reward::Positive);
        assert_eq!(n, 8);
        assert_eq!(l.table().non_null(), 8);
        assert_eq!(l.config(), config);
    }

    /// A rewarded forward move in 0b1100 (cluster: 0b1100, 0b0100, 0b1000), an unrewarded one
    /// from its member 0b1000, then a punished one in 0b1100 again.
    fn three_moves(spread: Spread) -> Clustering {
        let config = ClusteringConfig {
            spread,
            ..ClusteringConfig::default()
        };
        let mut l = Clustering::new(config, 4);
        let mut s = [0.0; 8];
        for (bits, reward) in [
            (0b1100u8, Reward::Positive),
            (0b1000, Reward::Zero),
            (0b1100, Reward::Negative),
        ] {
            for (k, v) in s.iter_mut().enumerate() {
                *v = if bits & (1 << k) != 0 { 0.5 } else { 0.0 };
            }
            learn_forward(&mut l, s, reward);
        }
        assert_eq!(l.config().spread, spread);
        l
    }

    #[test]
    fn a_shared_cluster_holds_one_value() {
        let fwd = action(10, 10);
        // Share: the members copy the world situation's new value each time.
        let shared = three_moves(Spread::Share);
        let world = shared.table().q(0b1100, fwd);
        assert!(world < 0.0);
        assert_eq!(shared.table().q(0b0100, fwd), world);
        assert_eq!(shared.table().q(0b1000, fwd), world);
        // Target: each member moves from its own Q, so 0b1000 (updated by the second move as
        // the world situation) ends apart from 0b1100.
        let target = three_moves(Spread::Target);
        assert_ne!(target.table().q(0b1000, fwd), target.table().q(0b1100, fwd));
    }

    #[test]
    fn learns_a_toy_task() {
        crate::tabular::table::learns_to_turn_away(
            Clustering::new(ClusteringConfig::default(), 21),
            2000,
        );
    }
}
