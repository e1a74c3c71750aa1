//! Every learner of the project behind one name and one type, and their model files.

use std::path::Path;

use khepera_sim::RobotModel;

use qlearn::mlp::{CompetitiveConfig, CompetitiveMlp, Qcon, QconConfig};
use qlearn::tabular::{
    Clustering, ClusteringConfig, DynaQ, DynaQConfig, Hamming, HammingConfig, Neighbourhood,
    QTable, QTableConfig, UncheckedDynaQ,
};
use qlearn::{ConfigError, Experience, Learner, Memory, Reflexes, Situation, WheelCommand};
use serde::{Deserialize, Serialize};
use som::{QKohon, QKohonConfig, QVecConfig, QVecKohon};

use crate::error::LabError;
use crate::model_file::{self, ModelFileError};
use crate::readings::Readings;

/// The learners, by the names the CLI and Python use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearnerKind {
    /// Look-up-table Q-learning (section 2.2).
    Qtable,
    /// Q-learning with Hamming generalisation at distance 1 (section 3.2).
    Hamming1,
    /// Q-learning with Hamming generalisation at distance 2 (section 3.2).
    Hamming2,
    /// Q-learning with statistical clustering (section 3.3).
    Cluster,
    /// Dyna-Q, 10 hypothetical experiences per real move (section 3.4).
    Dyna,
    /// QCON: one perceptron per action (section 4.2).
    Qcon,
    /// The competitive multilayer perceptron (section 5).
    Mlp,
    /// Q-KOHON: the self-organising map (section 6).
    Som,
    /// Q-KOHON with a Q value per action in each neurone and figure 48's recruitment
    /// (docs/REPRODUCTION.md, "A Q-KOHON that learns").
    #[serde(rename = "som-qvec")]
    SomQvec,
}

impl LearnerKind {
    /// Every learner, in the paper's order.
    pub const ALL: [Self; 9] = [
        Self::Qtable,
        Self::Hamming1,
        Self::Hamming2,
        Self::Cluster,
        Self::Dyna,
        Self::Qcon,
        Self::Mlp,
        Self::Som,
        Self::SomQvec,
    ];

    /// The learner's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Qtable => "qtable",
            Self::Hamming1 => "hamming1",
            Self::Hamming2 => "hamming2",
            Self::Cluster => "cluster",
            Self::Dyna => "dyna",
            Self::Qcon => "qcon",
            Self::Mlp => "mlp",
            Self::Som => "som",
            Self::SomQvec => "som-qvec",
        }
    }

    /// The learner named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// A one-line description.
    pub fn description(self) -> &'static str {
        match self {
            Self::Qtable => "look-up-table Q-learning, 256 situations x 25 actions (section 2.2)",
            Self::Hamming1 => "Q-learning + Hamming generalisation, distance 1 (section 3.2)",
            Self::Hamming2 => "Q-learning + Hamming generalisation, distance 2 (section 3.2)",
            Self::Cluster => "Q-learning + statistical clustering (section 3.3)",
            Self::Dyna => "Dyna-Q, 10 hypothetical updates per real move (section 3.4)",
            Self::Qcon => "QCON, one perceptron per action (section 4.2)",
            Self::Mlp => "competitive multilayer perceptron, 84 connections (section 5)",
            Self::Som => "Q-KOHON, 4x4 self-organising map, 176 connections (section 6)",
            Self::SomQvec => {
                "Q-KOHON variant: 4x4 map of situations, 25 Q values per neurone, 528 connections"
            }
        }
    }

    /// The paper's learning budget in real moves (figures 25 and 45). QCON is not measured in
    /// the paper; it gets plain Q-learning's budget, since it too learns each action apart.
    pub fn paper_budget(self) -> u32 {
        match self {
            Self::Qtable | Self::Qcon => 4_000,
            Self::Hamming1 | Self::Hamming2 | Self::Cluster => 2_000,
            Self::Dyna => 1_000,
            Self::Mlp => 500,
            Self::Som | Self::SomQvec => 100,
        }
    }

    /// A fresh learner with the paper's parameters, seeded with `seed`, whose exploration fades
    /// to zero at `horizon` learning moves (the training budget).
    pub fn build(self, seed: u64, horizon: u32) -> AnyLearner {
        self.build_with(seed, horizon, &Readings::default())
    }

    /// [`LearnerKind::build`], following `readings` where the text is ambiguous (the options
    /// that do not concern this learner are ignored).
    pub fn build_with(self, seed: u64, horizon: u32, readings: &Readings) -> AnyLearner {
        macro_rules! with_horizon {
            ($config:expr) => {{
                let mut config = $config;
                config.exploration.horizon = horizon;
                config
            }};
        }
        match self {
            Self::Qtable => AnyLearner::Qtable(Box::new(QTable::new(
                with_horizon!(QTableConfig::default()),
                seed,
            ))),
            Self::Hamming1 | Self::Hamming2 => {
                let mut config = with_horizon!(HammingConfig::default());
                config.radius = if self == Self::Hamming1 { 1 } else { 2 };
                let learner = Box::new(Hamming::new(config, seed));
                if self == Self::Hamming1 {
                    AnyLearner::Hamming1(learner)
                } else {
                    AnyLearner::Hamming2(learner)
                }
            }
            Self::Cluster => AnyLearner::Cluster(Box::new(Clustering::new(
                with_horizon!(ClusteringConfig {
                    forward: readings.cluster_forward,
                    motion: readings.cluster_motion,
                    spread: readings.cluster_spread,
                    ..ClusteringConfig::default()
                }),
                seed,
            ))),
            Self::Dyna => AnyLearner::Dyna(Box::new(DynaQ::new(
                with_horizon!(DynaQConfig {
                    planning: readings.dyna_planning,
                    ..DynaQConfig::default()
                }),
                seed,
            ))),
            Self::Qcon => AnyLearner::Qcon(Box::new(Qcon::new(
                with_horizon!(QconConfig::default()),
                seed,
            ))),
            Self::Mlp => AnyLearner::Mlp(Box::new(CompetitiveMlp::new(
                with_horizon!(CompetitiveConfig::default()),
                seed,
            ))),
            Self::Som => AnyLearner::Som(Box::new(QKohon::new(
                with_horizon!(QKohonConfig::default()),
                seed,
            ))),
            Self::SomQvec => AnyLearner::SomQvec(Box::new(QVecKohon::new(
                with_horizon!(QVecConfig::default()),
                seed,
            ))),
        }
    }
}

/// Any learner of the project. Boxed: a look-up table with its model is tens of kilobytes.
#[derive(Debug, Clone)]
pub enum AnyLearner {
    /// See [`LearnerKind::Qtable`].
    Qtable(Box<QTable>),
    /// See [`LearnerKind::Hamming1`].
    Hamming1(Box<Hamming>),
    /// See [`LearnerKind::Hamming2`].
    Hamming2(Box<Hamming>),
    /// See [`LearnerKind::Cluster`].
    Cluster(Box<Clustering>),
    /// See [`LearnerKind::Dyna`].
    Dyna(Box<DynaQ>),
    /// See [`LearnerKind::Qcon`].
    Qcon(Box<Qcon>),
    /// See [`LearnerKind::Mlp`].
    Mlp(Box<CompetitiveMlp>),
    /// See [`LearnerKind::Som`].
    Som(Box<QKohon>),
    /// See [`LearnerKind::SomQvec`].
    SomQvec(Box<QVecKohon>),
    /// A learner relieved by a reflex where its memory holds nothing (section 8, figure 48;
    /// see [`crate::reflex::Reflex`]). Its kind, model file and description are the inner
    /// learner's: the reflex is a setting of the run, as the forbidden sequences are.
    Reflexive(Box<Reflexes<AnyLearner>>),
}

/// Runs `$body` with `$l` bound to the learner inside `$any`, whatever its type.
macro_rules! dispatch {
    ($any:expr, $l:ident => $body:expr) => {
        match $any {
            AnyLearner::Qtable($l) => $body,
            AnyLearner::Hamming1($l) | AnyLearner::Hamming2($l) => $body,
            AnyLearner::Cluster($l) => $body,
            AnyLearner::Dyna($l) => $body,
            AnyLearner::Qcon($l) => $body,
            AnyLearner::Mlp($l) => $body,
            AnyLearner::Som($l) => $body,
            AnyLearner::SomQvec($l) => $body,
            AnyLearner::Reflexive($l) => $body,
        }
    };
}

impl AnyLearner {
    /// Which learner this is.
    pub fn kind(&self) -> LearnerKind {
        match self {
            Self::Qtable(_) => LearnerKind::Qtable,
            Self::Hamming1(_) => LearnerKind::Hamming1,
            Self::Hamming2(_) => LearnerKind::Hamming2,
            Self::Cluster(_) => LearnerKind::Cluster,
            Self::Dyna(_) => LearnerKind::Dyna,
            Self::Qcon(_) => LearnerKind::Qcon,
            Self::Mlp(_) => LearnerKind::Mlp,
            Self::Som(_) => LearnerKind::Som,
            Self::SomQvec(_) => LearnerKind::SomQvec,
            Self::Reflexive(r) => r.learner().kind(),
        }
    }

    /// The learner itself, without the reflex that may relieve it.
    pub fn without_reflexes(&self) -> &Self {
        match self {
            Self::Reflexive(r) => r.learner().without_reflexes(),
            other => other,
        }
    }

    /// The bytes of this learner's model file (a reflex is not saved).
    pub fn to_bytes(&self) -> Result<Vec<u8>, ModelFileError> {
        let kind = self.kind().name();
        match self {
            Self::Qtable(l) => model_file::encode(kind, l.as_ref()),
            Self::Hamming1(l) | Self::Hamming2(l) => model_file::encode(kind, l.as_ref()),
            Self::Cluster(l) => model_file::encode(kind, l.as_ref()),
            Self::Dyna(l) => model_file::encode(kind, l.as_ref()),
            Self::Qcon(l) => model_file::encode(kind, l.as_ref()),
            Self::Mlp(l) => model_file::encode(kind, l.as_ref()),
            Self::Som(l) => model_file::encode(kind, l.as_ref()),
            Self::SomQvec(l) => model_file::encode(kind, l.as_ref()),
            Self::Reflexive(r) => r.learner().to_bytes(),
        }
    }

    /// A learner from the bytes of a model file.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, ModelFileError> {
        let raw = model_file::decode_raw(bytes)?;
        let (name, _robot) = model_file::split_robot(raw.kind)?;
        let kind = LearnerKind::from_name(name).ok_or_else(|| ModelFileError::UnknownLearner {
            name: name.to_owned(),
        })?;
        let learner = match kind {
            LearnerKind::Qtable => Self::Qtable(model_file::decode_payload(&raw)?),
            LearnerKind::Hamming1 => Self::Hamming1(model_file::decode_payload(&raw)?),
            LearnerKind::Hamming2 => Self::Hamming2(model_file::decode_payload(&raw)?),
            LearnerKind::Cluster => Self::Cluster(model_file::decode_payload(&raw)?),
            // Read unchecked, then checked, so that a bad world model is named: postcard drops
            // the message of an error raised inside `DynaQ`'s own `Deserialize`.
            LearnerKind::Dyna => Self::Dyna(Box::new(
                model_file::decode_payload::<UncheckedDynaQ>(&raw)?
                    .check()
                    .map_err(|e| {
                        ModelFileError::corrupted(format!("Dyna-Q's world model is invalid: {e}"))
                    })?,
            )),
            LearnerKind::Qcon => Self::Qcon(model_file::decode_payload(&raw)?),
            LearnerKind::Mlp => Self::Mlp(model_file::decode_payload(&raw)?),
            LearnerKind::Som => Self::Som(model_file::decode_payload(&raw)?),
            LearnerKind::SomQvec => Self::SomQvec(model_file::decode_payload(&raw)?),
        };
        learner.checked()
    }

    /// Rejects decoded settings no learner could have been built with: a checksum only proves
    /// the file is the one written, not that it was written by this program. The
    /// configuration must pass its `validate` (the bounds of docs/LIMITS.md, "Learner
    /// configurations"), and a Hamming learner's stored neighbourhood must be the one its
    /// radius and weights give.
    fn checked(self) -> Result<Self, ModelFileError> {
        let learner = self.kind().name();
        self.validate()
            .map_err(|source| ModelFileError::Config { learner, source })?;
        if let Self::Hamming1(l) | Self::Hamming2(l) = &self {
            let c = l.config();
            if *l.neighbourhood() != Neighbourhood::new(c.radius, c.weights) {
                return Err(ModelFileError::corrupted(format!(
                    "the `{learner}` model's neighbourhood is not the one of radius {} and \
                     weights {:?}",
                    c.radius, c.weights
                )));
            }
        }
        Ok(self)
    }

    /// Checks the learner's configuration against its bounds (each configuration's
    /// `validate`): what a model file's reader requires, and what a learner built in code
    /// should pass before it drives a robot.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Qtable(l) => l.config().validate(),
            Self::Hamming1(l) | Self::Hamming2(l) => l.config().validate(),
            Self::Cluster(l) => l.config().validate(),
            Self::Dyna(l) => l.config().validate(),
            Self::Qcon(l) => l.config().validate(),
            Self::Mlp(l) => l.config().validate(),
            Self::Som(l) => l.config().validate(),
            Self::SomQvec(l) => l.config().validate(),
            Self::Reflexive(r) => r.learner().validate(),
        }
    }

    /// Saves the learner to `path`, atomically.
    pub fn save(&self, path: &Path) -> Result<(), LabError> {
        let bytes = self.to_bytes().map_err(|source| LabError::Model {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(model_file::write_atomic(path, &bytes)?)
    }

    /// The bytes of this learner's model file, learned for `robot` (the Khepera I's are
    /// [`AnyLearner::to_bytes`]'s).
    pub fn to_bytes_for(&self, robot: RobotModel) -> Result<Vec<u8>, ModelFileError> {
        let bytes = self.to_bytes()?;
        if robot.is_default() {
            return Ok(bytes);
        }
        let raw = model_file::decode_raw(&bytes)?;
        model_file::frame(&model_file::kind_for_robot(raw.kind, robot), raw.payload)
    }

    /// The robot the model file `bytes` was learned for (none named: the Khepera I).
    pub fn robot_of(bytes: &[u8]) -> Result<RobotModel, ModelFileError> {
        let raw = model_file::decode_raw(bytes)?;
        Ok(model_file::split_robot(raw.kind)?.1)
    }

    /// Saves the learner, learned for `robot`, to `path`, atomically.
    pub fn save_for(&self, path: &Path, robot: RobotModel) -> Result<(), LabError> {
        let bytes = self.to_bytes_for(robot).map_err(|source| LabError::Model {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(model_file::write_atomic(path, &bytes)?)
    }

    /// Loads a learner from `path` for `robot`: a model learned for another robot is refused
    /// (naming both) unless `allow_other_robot`.
    pub fn load_for(
        path: &Path,
        robot: RobotModel,
        allow_other_robot: bool,
    ) -> Result<Self, LabError> {
        let bytes = model_file::read(path)?;
        let model = |source| LabError::Model {
            path: path.to_path_buf(),
            source,
        };
        let learned = Self::robot_of(&bytes).map_err(model)?;
        if learned != robot && !allow_other_robot {
            return Err(LabError::OtherRobot {
                path: path.to_path_buf(),
                learned,
                robot,
            });
        }
        Self::from_bytes(&bytes).map_err(model)
    }

    /// Loads a learner from `path`.
    pub fn load(path: &Path) -> Result<Self, LabError> {
        let bytes = model_file::read(path)?;
        Self::from_bytes(&bytes).map_err(|source| LabError::Model {
            path: path.to_path_buf(),
            source,
        })
    }
}

impl Learner for AnyLearner {
    fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        dispatch!(self, l => l.act(situation, explore))
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        dispatch!(self, l => l.learn(experience))
    }

    fn memory(&self) -> Memory {
        dispatch!(self, l => l.memory())
    }

    fn iterations(&self) -> u32 {
        dispatch!(self, l => l.iterations())
    }

    fn assess(&self, situation: &Situation, command: WheelCommand) -> Option<qlearn::Assessment> {
        dispatch!(self, l => l.assess(situation, command))
    }

    fn knows(&self, situation: &Situation) -> bool {
        dispatch!(self, l => l.knows(situation))
    }

    fn associate(&mut self, situation: &Situation, command: WheelCommand) {
        dispatch!(self, l => l.associate(situation, command))
    }

    fn reflex_acts(&self, situation: &Situation) -> bool {
        dispatch!(self, l => l.reflex_acts(situation))
    }

    fn act_alone(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        dispatch!(self, l => l.act_alone(situation, explore))
    }
}

impl qlearn::Controller for AnyLearner {
    /// A learner used as a fixed controller acts greedily.
    fn decide(&mut self, situation: &Situation) -> WheelCommand {
        self.act(situation, false)
    }
}

impl AnyLearner {
    /// The map learners' per-neurone Q (figure 43): Q-KOHON's Q weights, `som-qvec`'s Q of each
    /// neurone's greedy action. `None` for the other learners.
    pub fn neuron_q_values(&self) -> Option<[f32; som::qkohon::NEURONS]> {
        match self.without_reflexes() {
            Self::Som(l) => Some(l.q_values()),
            Self::SomQvec(l) => Some(l.q_values()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use qlearn::Reward;

    use super::*;

    /// Dyna-Q after `moves` moves over a fixed cycle of situations.
    fn trained_dyna(moves: u32) -> AnyLearner {
        let mut learner = LearnerKind::Dyna.build(5, moves);
        let situation = |k: u32| -> Situation {
            core::array::from_fn(|i| if (k >> i) & 1 == 1 { 0.9 } else { 0.0 })
        };
        for k in 0..moves {
            let s = situation(k % 37);
            let action = learner.act(&s, true);
            learner.learn(&Experience {
                situation: s,
                action,
                reward: [Reward::Negative, Reward::Zero, Reward::Positive][k as usize % 3],
                next: situation((k + 1) % 37),
            });
        }
        learner
    }

    #[test]
    fn a_dyna_model_round_trips() {
        let learner = trained_dyna(300);
        let AnyLearner::Dyna(before) = &learner else {
            unreachable!()
        };
        assert!(before.model().seen() > 20);
        let bytes = learner.to_bytes().unwrap();
        let AnyLearner::Dyna(after) = AnyLearner::from_bytes(&bytes).unwrap() else {
            panic!("not a Dyna-Q")
        };
        assert_eq!(&after, before);
        assert_eq!(AnyLearner::Dyna(after).to_bytes().unwrap(), bytes);
    }

    /// A model file of `learner` (a Dyna-Q) whose world model is `entries`, `unmodelled`.
    fn with_model(learner: &AnyLearner, entries: &[(u16, u8)], unmodelled: u32) -> Vec<u8> {
        let AnyLearner::Dyna(dyna) = learner else {
            unreachable!()
        };
        // postcard writes a struct as its fields in order: the table, the model, the rest.
        let payload = postcard::to_allocvec(dyna.as_ref()).unwrap();
        let table = postcard::to_allocvec(dyna.table()).unwrap().len();
        let model = postcard::to_allocvec(dyna.model()).unwrap().len();
        let mut forged = payload[..table].to_vec();
        forged.extend(postcard::to_allocvec(&(entries, unmodelled)).unwrap());
        forged.extend_from_slice(&payload[table + model..]);
        model_file::frame("dyna", &forged).unwrap()
    }

    #[test]
    fn readings_reach_the_learners_and_their_model_files() {
        use qlearn::tabular::{DynaPlanning, ForwardCluster, MotionRule};
        let readings = Readings {
            dyna_planning: DynaPlanning::ActionsLikeReal,
            cluster_forward: ForwardCluster::AllFewer,
            cluster_motion: MotionRule::NetTranslation,
            ..Readings::default()
        };
        let dyna = LearnerKind::Dyna.build_with(5, 1_000, &readings);
        let cluster = LearnerKind::Cluster.build_with(5, 2_000, &readings);
        let (AnyLearner::Dyna(d), AnyLearner::Cluster(c)) = (&dyna, &cluster) else {
            unreachable!()
        };
        assert_eq!(d.config().planning, DynaPlanning::ActionsLikeReal);
        assert_eq!(d.config().exploration.horizon, 1_000);
        assert_eq!(c.config().forward, ForwardCluster::AllFewer);
        assert_eq!(c.config().motion, MotionRule::NetTranslation);
        for learner in [dyna, cluster] {
            let back = AnyLearner::from_bytes(&learner.to_bytes().unwrap()).unwrap();
            assert_eq!(back.to_bytes().unwrap(), learner.to_bytes().unwrap());
        }
        let AnyLearner::Dyna(d) = LearnerKind::Dyna.build(5, 1_000) else {
            unreachable!()
        };
        assert_eq!(d.config().planning, DynaPlanning::SeenPairs);
    }

    #[test]
    fn a_model_file_names_its_robot_and_khepera_files_are_unchanged() {
        let learner = LearnerKind::Qtable.build(3, 100);
        let plain = learner.to_bytes().unwrap();
        assert_eq!(learner.to_bytes_for(RobotModel::Khepera1).unwrap(), plain);
        assert_eq!(AnyLearner::robot_of(&plain).unwrap(), RobotModel::Khepera1);
        let epuck = learner.to_bytes_for(RobotModel::Epuck).unwrap();
        assert_ne!(epuck, plain);
        assert_eq!(AnyLearner::robot_of(&epuck).unwrap(), RobotModel::Epuck);
        // The same learner either way.
        let back = AnyLearner::from_bytes(&epuck).unwrap();
        assert_eq!(back.to_bytes().unwrap(), plain);

        let dir = std::env::temp_dir().join(format!("khepera-robot-of-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("e.kmodel");
        learner.save_for(&path, RobotModel::Epuck).unwrap();
        let err = AnyLearner::load_for(&path, RobotModel::Khepera1, false)
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("learned for the epuck model and cannot drive the khepera1"),
            "{err}"
        );
        assert!(AnyLearner::load_for(&path, RobotModel::Khepera1, true).is_ok());
        assert!(AnyLearner::load_for(&path, RobotModel::Epuck, false).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_bad_dyna_model_is_a_clear_error() {
        let learner = trained_dyna(50);
        // The splice itself is faithful: the learner's own entries load.
        let AnyLearner::Dyna(dyna) = &learner else {
            unreachable!()
        };
        let own: Vec<(u16, u8)> = dyna
            .model()
            .transitions()
            .map(|t| {
                let pair = u16::from(t.situation) * 25 + t.action as u16;
                let code = match t.reward {
                    Reward::Negative => 1,
                    Reward::Zero => 2,
                    Reward::Positive => 3,
                };
                (pair << 2 | code, t.next)
            })
            .collect();
        let back = AnyLearner::from_bytes(&with_model(&learner, &own, 0)).unwrap();
        assert_eq!(back.to_bytes().unwrap(), learner.to_bytes().unwrap());

        let too_many: Vec<(u16, u8)> = (0..2_049u16).map(|p| (p << 2 | 1, 0)).collect();
        let cases: [(&[(u16, u8)], &str); 5] = [
            (
                &[(9 << 2 | 1, 0), (5 << 2 | 1, 0)],
                "does not follow pair 9",
            ),
            (&[(5 << 2 | 1, 0), (5 << 2 | 2, 0)], "each pair once"),
            (&[(6_400 << 2 | 1, 0)], "pair 6400, not below 6,400"),
            (&[(5 << 2, 0)], "reward code 0"),
            (&too_many, "2049 pairs, more than its capacity of 2048"),
        ];
        for (entries, expected) in cases {
            let err = AnyLearner::from_bytes(&with_model(&learner, entries, 0))
                .unwrap_err()
                .to_string();
            assert!(
                err.contains("Dyna-Q's world model is invalid") && err.contains(expected),
                "{expected}: {err}"
            );
        }
    }

    /// A Dyna-Q model file with `planning_steps` hypothetical experiences a move, its
    /// checksum valid: what a file forged with any tool that can compute a CRC-32 looks like.
    fn dyna_file_with_planning_steps(planning_steps: u32) -> Vec<u8> {
        let config = DynaQConfig {
            planning_steps,
            ..DynaQConfig::default()
        };
        AnyLearner::Dyna(Box::new(DynaQ::new(config, 3)))
            .to_bytes()
            .unwrap()
    }

    #[test]
    fn a_dyna_model_planning_u32_max_steps_a_move_is_refused_naming_the_field() {
        let bytes = dyna_file_with_planning_steps(u32::MAX);
        // The frame is sound: only the configuration is refused.
        assert!(model_file::decode_raw(&bytes).is_ok());
        let err = AnyLearner::from_bytes(&bytes).unwrap_err();
        assert!(
            matches!(
                err,
                ModelFileError::Config {
                    learner: "dyna",
                    ..
                }
            ),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            "the `dyna` model's configuration is refused: planning_steps is 4294967295, above \
             its bound of 1000 (the hypothetical experiences after one real move)"
        );
        // The bound itself loads, one more does not.
        let at = dyna_file_with_planning_steps(qlearn::tabular::MAX_PLANNING_STEPS);
        assert!(AnyLearner::from_bytes(&at).is_ok());
        let past = dyna_file_with_planning_steps(qlearn::tabular::MAX_PLANNING_STEPS + 1);
        assert!(AnyLearner::from_bytes(&past).is_err());
    }

    #[test]
    fn the_file_loader_of_python_and_the_cli_refuses_the_stalling_dyna_model() {
        // `AnyLearner::load` is what `khepera control --model`, `run --model` and the Python
        // `Learner.load` call: the model is refused before any step runs.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stall.kmodel");
        std::fs::write(&path, dyna_file_with_planning_steps(u32::MAX)).unwrap();
        let err = AnyLearner::load(&path).unwrap_err().to_string();
        assert!(err.contains("stall.kmodel"), "{err}");
        assert!(err.contains("planning_steps is 4294967295"), "{err}");
    }

    #[test]
    fn every_learner_the_commands_build_is_within_its_bounds() {
        use qlearn::tabular::{DynaPlanning, ForwardCluster, MotionRule, Spread};
        for kind in LearnerKind::ALL {
            for horizon in [0, 1, 1_000, u32::MAX] {
                let learner = kind.build(9, horizon);
                assert_eq!(learner.validate(), Ok(()), "{}", kind.name());
            }
            for planning in [DynaPlanning::ActionsStay, DynaPlanning::ActionsLikeReal] {
                let readings = Readings {
                    dyna_planning: planning,
                    cluster_forward: ForwardCluster::AllFewer,
                    cluster_motion: MotionRule::NetTranslation,
                    cluster_spread: Spread::Share,
                    ..Readings::default()
                };
                assert_eq!(kind.build_with(9, 100, &readings).validate(), Ok(()));
            }
        }
    }

    #[test]
    fn a_configuration_no_learner_can_use_is_refused_naming_the_field() {
        let qtable = QTable::new(
            QTableConfig {
                gamma: f32::NAN,
                ..QTableConfig::default()
            },
            1,
        );
        let err = AnyLearner::from_bytes(&AnyLearner::Qtable(Box::new(qtable)).to_bytes().unwrap())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`qtable`") && err.contains("gamma is NaN"),
            "{err}"
        );
        let som = QKohon::new(
            QKohonConfig {
                max_speed: 0,
                ..QKohonConfig::default()
            },
            1,
        );
        let err = AnyLearner::from_bytes(&AnyLearner::Som(Box::new(som)).to_bytes().unwrap())
            .unwrap_err()
            .to_string();
        assert!(err.contains("max_speed is 0, outside 1..=127"), "{err}");
    }

    #[test]
    fn a_hamming_neighbourhood_that_is_not_its_radius_s_is_refused() {
        let h2 = Hamming::new(
            HammingConfig {
                radius: 2,
                ..HammingConfig::default()
            },
            1,
        );
        // postcard writes the table, then the neighbourhood's fields in order, the radius (a
        // u8, one byte) first: radius 2's 37 masks under a radius of 1.
        let mut payload = postcard::to_allocvec(h2.table()).unwrap();
        let neighbourhood = postcard::to_allocvec(h2.neighbourhood()).unwrap();
        assert_eq!(neighbourhood[0], 2);
        payload.extend_from_slice(&neighbourhood);
        let honest = model_file::frame("hamming2", &payload).unwrap();
        assert!(AnyLearner::from_bytes(&honest).is_ok());
        payload[postcard::to_allocvec(h2.table()).unwrap().len()] = 1;
        let forged = model_file::frame("hamming2", &payload).unwrap();
        let err = AnyLearner::from_bytes(&forged).unwrap_err().to_string();
        assert!(
            err.contains("neighbourhood is not the one of radius 1"),
            "{err}"
        );
    }
}
