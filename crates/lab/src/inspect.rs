//! What a saved model holds, readably: [`describe`] summarises any learner (its kind, memory,
//! and the table, map or weight matrices it learned) and [`write_prototypes`] draws Q-KOHON's
//! map as the paper's figure 42 (each neurone's prototype situation, action and Q).

use std::path::Path;

use khepera_sim::SimConfig;
use plotters::prelude::*;
use qlearn::mlp::{CompetitiveMlp, Dense, Qcon};
use qlearn::tabular::Table;
use qlearn::{Learner, Memory, SENSORS, actions};
use serde::Serialize;
use som::QKohon;
use som::qkohon::{LEFT, NEURONS, Q, RIGHT};

use crate::error::LabError;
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
        AnyLearner::Mlp(l) => Details::Network(mlp_summary(l)),
        AnyLearner::Qcon(l) => Details::Network(qcon_summary(l)),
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

fn map_summary(learner: &QKohon) -> MapSummary {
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
    let columns = neurons.iter().map(|n| n.column + 1).max().unwrap_or(0);
    let rows = neurons.iter().map(|n| n.row + 1).max().unwrap_or(0);
    let q = learner.q_values();
    MapSummary {
        columns,
        rows,
        all_q_non_negative: q.iter().all(|&v| v >= 0.0),
        mean_q: q.iter().sum::<f32>() / NEURONS as f32,
        neurons,
    }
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
    use qlearn::mlp::competitive::HIDDEN;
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
    use qlearn::mlp::qcon::QCON_HIDDEN;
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

/// Side of one neurone's panel, pixels.
const PANEL: u32 = 200;
/// Height of the title band, pixels.
const TITLE: u32 = 36;
/// Pixels per millimetre inside a panel.
const PANEL_SCALE: f64 = 1.6;
/// Length of a segment for a weight of 1.0, mm.
const UNIT_MM: f64 = 30.0;

/// Draws Q-KOHON's map like the paper's figure 42: one panel per neurone laid out as the grid
/// (N1 top left), each with the robot's body, a segment per sensor pointing outwards from the
/// sensor whose length is the neurone's weight for it (grey circle: 1.0), the neurone's action
/// in speed units and its Q (green when non-negative, red otherwise).
pub fn write_prototypes(path: &Path, learner: &QKohon, title: &str) -> Result<(), LabError> {
    let fail = |e: &dyn std::fmt::Display| LabError::Plot {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let map = map_summary(learner);
    let (columns, rows) = (map.columns.max(1) as u32, map.rows.max(1) as u32);
    // Drawn in memory, then written (and checked) as one file: plotters' own file
    // output does not report a failed write.
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, (columns * PANEL, rows * PANEL + TITLE))
        .into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    root.draw(&Text::new(title.to_string(), (10, 10), ("sans-serif", 15)))
        .map_err(|e| fail(&e))?;
    let sim = SimConfig::default();
    let radius = f64::from(sim.body.radius_mm);
    for neuron in &map.neurons {
        let origin = (
            neuron.column as u32 * PANEL,
            neuron.row as u32 * PANEL + TITLE,
        );
        let panel = root.clone().shrink(origin, (PANEL, PANEL));
        panel
            .draw(&Rectangle::new(
                [(0, 0), (PANEL as i32 - 1, PANEL as i32 - 1)],
                RGBColor(180, 180, 180),
            ))
            .map_err(|e| fail(&e))?;
        let centre = (f64::from(PANEL) / 2.0, f64::from(PANEL) / 2.0 + 8.0);
        // Robot frame: forward drawn upwards, left to the left.
        let px = |x: f64, y: f64| -> (i32, i32) {
            (
                (centre.0 - y * PANEL_SCALE).round() as i32,
                (centre.1 - x * PANEL_SCALE).round() as i32,
            )
        };
        panel
            .draw(&Circle::new(
                px(0.0, 0.0),
                ((radius + UNIT_MM) * PANEL_SCALE) as i32,
                RGBColor(215, 215, 215),
            ))
            .map_err(|e| fail(&e))?;
        panel
            .draw(&Circle::new(
                px(0.0, 0.0),
                (radius * PANEL_SCALE) as i32,
                BLACK.stroke_width(1),
            ))
            .map_err(|e| fail(&e))?;
        for (k, &weight) in neuron.sensors.iter().enumerate() {
            let [sx, sy] = sim.sensor.positions_mm[k].map(f64::from);
            let norm = sx.hypot(sy).max(1e-6);
            let length = f64::from(weight.clamp(0.0, 1.5)) * UNIT_MM;
            let end = (sx + length * sx / norm, sy + length * sy / norm);
            panel
                .draw(&PathElement::new(
                    vec![px(sx, sy), px(end.0, end.1)],
                    BLUE.stroke_width(3),
                ))
                .map_err(|e| fail(&e))?;
            panel
                .draw(&Circle::new(px(sx, sy), 2, BLACK.filled()))
                .map_err(|e| fail(&e))?;
            let label = px(sx * 0.6, sy * 0.6);
            panel
                .draw(&Text::new(
                    format!("{}", k + 1),
                    (label.0 - 3, label.1 - 5),
                    ("sans-serif", 10),
                ))
                .map_err(|e| fail(&e))?;
        }
        let q_colour = if neuron.q >= 0.0 {
            RGBColor(0, 130, 0)
        } else {
            RGBColor(200, 0, 0)
        };
        panel
            .draw(&Text::new(
                format!("N{}", neuron.index + 1),
                (6, 5),
                ("sans-serif", 13).into_font().color(&BLACK),
            ))
            .map_err(|e| fail(&e))?;
        panel
            .draw(&Text::new(
                format!("Q {:+.2}", neuron.q),
                (PANEL as i32 - 62, 5),
                ("sans-serif", 13).into_font().color(&q_colour),
            ))
            .map_err(|e| fail(&e))?;
        panel
            .draw(&Text::new(
                format!("action ({}, {})", neuron.command[0], neuron.command[1]),
                (6, PANEL as i32 - 18),
                ("sans-serif", 12),
            ))
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))?;
    drop(root);
    khepera_files::write_atomic(path, svg.as_bytes())?;
    Ok(())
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

    #[test]
    fn the_prototypes_svg_has_sixteen_panels() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("map.svg");
        let AnyLearner::Som(learner) = LearnerKind::Som.build(3, 100) else {
            unreachable!()
        };
        write_prototypes(&path, &learner, "test").unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            (1..=16)
                .filter(|k| svg.contains(&format!("\nN{k}\n</text>")))
                .count(),
            16
        );
    }
}
