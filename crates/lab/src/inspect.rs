//! What a saved model holds, readably: [`describe`] summarises any learner (its kind, memory,
//! and the table, map or weight matrices it learned); [`map_summary`] is Q-KOHON's map, which
//! the plotting crate draws as the paper's figure 42.

use qlearn::mlp::{CompetitiveMlp, Dense, Qcon};
use qlearn::tabular::Table;
use qlearn::{Learner, Memory, SENSORS, actions};
use serde::Serialize;
use som::qkohon::{LEFT, NEURONS, Q, RIGHT};
use som::{QKohon, QVecKohon};

use crate::learners::{AnyLearner, LearnerKind};

/// A model's description: the same for every learner, then what its kind stores.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelDescription {
    /// The learner.
    pub learner: LearnerKind,
    /// Its one-line description.
    pub description: &'static str,
    /// Real moves it learned from.
    pub iterations: u32,
    /// Its memory in the paper's terms.
    pub memory: MemoryDescription,
    /// What it learned.
    pub details: Details,
}

/// A learner's memory: non-null table entries or connections.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum MemoryDescription {
    /// A look-up table.
    Table {
        /// Entries whose Q is not 0.
        non_null: u32,
        /// Entries of the table.
        entries: u32,
        /// `non_null` in percent of `entries`.
        non_null_percent: f32,
    },
    /// A network.
    Connections {
        /// Its number of connections.
        connections: u32,
    },
}

impl From<Memory> for MemoryDescription {
    fn from(memory: Memory) -> Self {
        match memory {
            Memory::Table { non_null, entries } => Self::Table {
                non_null,
                entries,
                non_null_percent: memory.figure(),
            },
            Memory::Connections(connections) => Self::Connections { connections },
        }
    }
}

/// What a learner stores, by family.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Details {
    /// The look-up-table learners.
    Table(TableSummary),
    /// Q-KOHON.
    Map(MapSummary),
    /// QCON and the competitive perceptron.
    Network(NetworkSummary),
}

/// A look-up table, summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableSummary {
    /// The command of each action column, `[left, right]` in Khepera speed units.
    pub actions: Vec<[i16; 2]>,
    /// Non-null entries per action column.
    pub non_null_per_action: Vec<u32>,
    /// The situations seen (those with a non-null entry), by code.
    pub situations: Vec<SituationSummary>,
    /// Dyna-Q's world model; `None` (and absent from JSON) for the other table learners.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world_model: Option<WorldModelSummary>,
}

/// Dyna-Q's world model, summarised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct WorldModelSummary {
    /// Situation-action pairs it holds.
    pub pairs: u32,
    /// The most it can hold.
    pub capacity: usize,
    /// Real moves whose new pair it could not hold, being full (0 while every pair fits).
    pub unmodelled: u32,
}

/// One row of a table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SituationSummary {
    /// The situation code: bit `k` set when sensor `k + 1` reads 0.2 or more.
    pub code: u8,
    /// Non-null entries of the row.
    pub non_null: u32,
    /// The greedy action (the first of the row's maxima).
    pub greedy_action: usize,
    /// Its command, `[left, right]`.
    pub command: [i16; 2],
    /// Its Q value.
    pub q: f32,
}

/// Q-KOHON's map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapSummary {
    /// Columns of the grid.
    pub columns: usize,
    /// Rows of the grid.
    pub rows: usize,
    /// Every neurone, in index order (neurone `n` at column `n % columns`, row `n / columns`).
    pub neurons: Vec<NeuronSummary>,
    /// Whether every neurone's Q is non-negative (section 6.2's sign of a correct behaviour).
    pub all_q_non_negative: bool,
    /// The mean Q of the neurones (figure 44).
    pub mean_q: f32,
}

impl MapSummary {
    /// The map of `neurons` on `grid`, their Q values `q` (one per neurone, in index order).
    fn of(grid: som::Grid, q: &[f32; NEURONS], neurons: Vec<NeuronSummary>) -> Self {
        Self {
            columns: usize::from(grid.columns),
            rows: usize::from(grid.rows),
            neurons,
            all_q_non_negative: q.iter().all(|&v| v >= 0.0),
            mean_q: q.iter().sum::<f32>() / NEURONS as f32,
        }
    }
}

/// One neurone of the map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NeuronSummary {
    /// Its index (the paper's N1 is index 0).
    pub index: usize,
    /// Its column on the grid.
    pub column: usize,
    /// Its row on the grid.
    pub row: usize,
    /// Its eight sensor weights: the prototype situation of figure 42.
    pub sensors: [f32; SENSORS],
    /// Its motor weights, normalised to [-1, 1].
    pub motors: [f32; 2],
    /// Its action `[left, right]` in Khepera speed units.
    pub command: [i16; 2],
    /// Its Q weight.
    pub q: f32,
}

/// A network's weight matrices.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetworkSummary {
    /// Every layer, in order.
    pub layers: Vec<LayerWeights>,
}

/// One layer: `weights[o][i]` connects input `i` to output `o`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerWeights {
    /// The layer's name.
    pub name: String,
    /// The inputs' names (`1` is the threshold's constant input).
    pub inputs: Vec<String>,
    /// The outputs' names.
    pub outputs: Vec<String>,
    /// The weights, one row per output.
    pub weights: Vec<Vec<f32>>,
}

/// Describes `learner`.
pub fn describe(learner: &AnyLearner) -> ModelDescription {
    let learner = learner.without_reflexes();
    let kind = learner.kind();
    let details = match learner {
        AnyLearner::Qtable(l) => Details::Table(table_summary(l.table())),
        AnyLearner::Hamming1(l) | AnyLearner::Hamming2(l) => {
            Details::Table(table_summary(l.table()))
        }
        AnyLearner::Cluster(l) => Details::Table(table_summary(l.table())),
        AnyLearner::Dyna(l) => {
            let model = l.model();
            Details::Table(TableSummary {
                world_model: Some(WorldModelSummary {
                    pairs: model.seen(),
                    capacity: model.capacity(),
                    unmodelled: model.unmodelled(),
                }),
                ..table_summary(l.table())
            })
        }
        AnyLearner::Som(l) => Details::Map(map_summary(l)),
        AnyLearner::SomQvec(l) => Details::Map(qvec_map_summary(l)),
        AnyLearner::Mlp(l) => Details::Network(mlp_summary(l)),
        AnyLearner::Qcon(l) => Details::Network(qcon_summary(l)),
        AnyLearner::Reflexive(_) => unreachable!("without_reflexes unwraps a reflex"),
    };
    ModelDescription {
        learner: kind,
        description: kind.description(),
        iterations: learner.iterations(),
        memory: learner.memory().into(),
        details,
    }
}

fn command_pair(command: qlearn::WheelCommand) -> [i16; 2] {
    [command.left, command.right]
}

fn table_summary(table: &Table) -> TableSummary {
    let q = table.q_values();
    let mut non_null_per_action = vec![0u32; actions::ACTIONS];
    let mut situations = Vec::new();
    for (code, row) in q.iter().enumerate() {
        let mut non_null = 0;
        let mut greedy = 0;
        for (a, &v) in row.iter().enumerate() {
            if v != 0.0 {
                non_null += 1;
                non_null_per_action[a] += 1;
            }
            if v > row[greedy] {
                greedy = a;
            }
        }
        if non_null > 0 {
            situations.push(SituationSummary {
                code: code as u8,
                non_null,
                greedy_action: greedy,
                command: command_pair(actions::command(greedy)),
                q: row[greedy],
            });
        }
    }
    TableSummary {
        actions: (0..actions::ACTIONS)
            .map(|a| command_pair(actions::command(a)))
            .collect(),
        non_null_per_action,
        situations,
        world_model: None,
    }
}

/// Q-KOHON's map: every neurone's place on the grid, prototype situation, action and Q.
pub fn map_summary(learner: &QKohon) -> MapSummary {
    let grid = learner.grid();
    let neurons: Vec<NeuronSummary> = learner
        .neurons()
        .iter()
        .enumerate()
        .map(|(n, w)| {
            let (column, row) = grid.position(n);
            let mut sensors = [0.0; SENSORS];
            sensors.copy_from_slice(&w[..SENSORS]);
            NeuronSummary {
                index: n,
                column,
                row,
                sensors,
                motors: [w[LEFT], w[RIGHT]],
                command: learner.command(n).map(command_pair).unwrap_or([0, 0]),
                q: w[Q],
            }
        })
        .collect();
    MapSummary::of(grid, &learner.q_values(), neurons)
}

/// `som-qvec`'s map: each neurone's prototype, its greedy action (the first of its vector's
/// maxima) and that action's Q.
fn qvec_map_summary(learner: &QVecKohon) -> MapSummary {
    let grid = learner.grid();
    let q = learner.q_values();
    let scale = f32::from(actions::SPEEDS[actions::SPEEDS.len() - 1]);
    let neurons: Vec<NeuronSummary> = learner
        .prototypes()
        .iter()
        .enumerate()
        .map(|(n, sensors)| {
            let (column, row) = grid.position(n);
            let command = learner.command(n).unwrap_or(qlearn::WheelCommand::STOP);
            NeuronSummary {
                index: n,
                column,
                row,
                sensors: *sensors,
                motors: [command.left, command.right].map(|v| f32::from(v) / scale),
                command: command_pair(command),
                q: q[n],
            }
        })
        .collect();
    MapSummary::of(grid, &q, neurons)
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|k| format!("{prefix}{k}")).collect()
}

fn sensor_names() -> Vec<String> {
    names("s", SENSORS)
}

fn layer<const IN: usize, const OUT: usize>(
    name: String,
    inputs: Vec<String>,
    outputs: Vec<String>,
    dense: &Dense<IN, OUT>,
) -> LayerWeights {
    LayerWeights {
        name,
        inputs,
        outputs,
        weights: dense.weights().iter().map(|r| r.to_vec()).collect(),
    }
}

fn mlp_summary(mlp: &CompetitiveMlp) -> NetworkSummary {
    use qlearn::mlp::COMPETITIVE_HIDDEN as HIDDEN;
    let mut hidden_in = sensor_names();
    hidden_in.push("1".into());
    let mut output_in = names("h", HIDDEN);
    output_in.extend(sensor_names());
    let outputs = ["left+", "left-", "right+", "right-"]
        .map(String::from)
        .to_vec();
    NetworkSummary {
        layers: vec![
            layer(
                "hidden (tanh)".into(),
                hidden_in,
                names("h", HIDDEN),
                mlp.hidden(),
            ),
            layer("output (tanh)".into(), output_in, outputs, mlp.output()),
        ],
    }
}

fn qcon_summary(qcon: &Qcon) -> NetworkSummary {
    use qlearn::mlp::QCON_HIDDEN;
    let mut hidden_in = sensor_names();
    hidden_in.push("1".into());
    let mut output_in = names("h", QCON_HIDDEN);
    output_in.push("1".into());
    let mut layers = Vec::new();
    for (a, net) in qcon.nets().iter().enumerate() {
        let c = actions::command(a);
        let action = format!("action {a} ({}, {})", c.left, c.right);
        layers.push(layer(
            format!("{action} hidden (tanh)"),
            hidden_in.clone(),
            names("h", QCON_HIDDEN),
            net.hidden(),
        ));
        layers.push(layer(
            format!("{action} output (linear)"),
            output_in.clone(),
            vec!["Q".into()],
            net.output(),
        ));
    }
    NetworkSummary { layers }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fresh_map_is_described_neurone_by_neurone() {
        let learner = LearnerKind::Som.build(3, 100);
        let d = describe(&learner);
        let Details::Map(map) = &d.details else {
            panic!("not a map: {d:?}")
        };
        assert_eq!((map.columns, map.rows, map.neurons.len()), (4, 4, 16));
        assert!(map.all_q_non_negative, "a fresh map's Q are all 0");
        assert_eq!(
            d.memory,
            MemoryDescription::Connections { connections: 176 }
        );
    }

    #[test]
    fn a_fresh_table_has_seen_nothing() {
        let d = describe(&LearnerKind::Qtable.build(3, 100));
        let Details::Table(t) = &d.details else {
            panic!("not a table")
        };
        assert!(t.situations.is_empty());
        assert_eq!(t.non_null_per_action.len(), 25);
        assert_eq!(t.world_model, None);
    }

    #[test]
    fn dyna_shows_its_world_model() {
        let d = describe(&LearnerKind::Dyna.build(3, 100));
        let Details::Table(t) = &d.details else {
            panic!("not a table")
        };
        assert_eq!(
            t.world_model,
            Some(WorldModelSummary {
                pairs: 0,
                capacity: qlearn::tabular::MODEL_PAIRS,
                unmodelled: 0
            })
        );
    }

    #[test]
    fn the_networks_list_every_connection() {
        for kind in [LearnerKind::Mlp, LearnerKind::Qcon] {
            let d = describe(&kind.build(3, 100));
            let Details::Network(n) = &d.details else {
                panic!("not a network")
            };
            let weights: usize = n
                .layers
                .iter()
                .map(|l| l.weights.iter().map(Vec::len).sum::<usize>())
                .sum();
            let MemoryDescription::Connections { connections } = d.memory else {
                panic!("no connections")
            };
            assert_eq!(weights, connections as usize, "{kind:?}");
        }
    }
}
