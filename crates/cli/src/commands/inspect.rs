//! `khepera inspect`: what a saved model holds, as text or JSON, and a map learner's figure 42.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use khepera_lab::inspect::{
    Details, LayerWeights, MapSummary, MemoryDescription, ModelDescription, TableSummary, describe,
};
use khepera_lab::learners::AnyLearner;
use khepera_plot::prototypes_svg::write_map;
use qlearn::Learner;

use crate::args::inspect::InspectArgs;
use crate::output;

/// `inspect`'s arguments, resolved.
struct InspectSettings {
    model: PathBuf,
    json: bool,
    svg: Option<PathBuf>,
}

impl InspectSettings {
    fn resolve(args: InspectArgs) -> Self {
        Self {
            model: args.model,
            json: args.json,
            svg: args.svg,
        }
    }
}

/// Loads the model, prints its description and draws its map when asked.
pub fn execute(args: InspectArgs) -> anyhow::Result<()> {
    let settings = InspectSettings::resolve(args);
    let learner = AnyLearner::load(&settings.model)?;
    if let Some(svg) = &settings.svg {
        let Details::Map(map) = describe(&learner).details else {
            anyhow::bail!(
                "--svg draws a map learner's prototypes (figure 42: `som` or `som-qvec`); {} \
                 holds a `{}` model, which has no map",
                settings.model.display(),
                learner.kind().name()
            );
        };
        let title = format!(
            "{} prototypes (figure 42): {}, after {} learning moves",
            learner.kind().name(),
            settings.model.display(),
            learner.iterations()
        );
        write_map(svg, &map, &title).with_context(|| format!("cannot draw {}", svg.display()))?;
    }
    let description = describe(&learner);
    if settings.json {
        output::json(&serde_json::to_value(&description)?);
    } else {
        output::print(&text(&settings, &description));
        if let Some(svg) = &settings.svg {
            output::note(&format!("map prototypes drawn to {}", svg.display()));
        }
    }
    Ok(())
}

fn text(settings: &InspectSettings, d: &ModelDescription) -> String {
    let mut s = String::new();
    let memory = match d.memory {
        MemoryDescription::Table {
            non_null,
            entries,
            non_null_percent,
        } => {
            format!("{non_null} non-null Q values of {entries} ({non_null_percent:.1} %)")
        }
        MemoryDescription::Connections { connections } => format!("{connections} connections"),
    };
    let _ = writeln!(
        s,
        "{}: {} ({})",
        settings.model.display(),
        d.learner.name(),
        d.description
    );
    let _ = writeln!(s, "learned from {} moves; memory: {memory}\n", d.iterations);
    match &d.details {
        Details::Table(t) => table_text(&mut s, t),
        Details::Map(m) => map_text(&mut s, m),
        Details::Network(n) => {
            for layer in &n.layers {
                layer_text(&mut s, layer);
            }
        }
    }
    s
}

fn table_text(s: &mut String, t: &TableSummary) {
    if let Some(w) = &t.world_model {
        let _ = writeln!(
            s,
            "world model (Dyna-Q): {} situation-action pairs of at most {}; {} real moves not modelled for want of room\n",
            w.pairs, w.capacity, w.unmodelled
        );
    }
    let _ = writeln!(s, "non-null Q values per action (left, right):");
    for (commands, counts) in t.actions.chunks(5).zip(t.non_null_per_action.chunks(5)) {
        let cells: Vec<String> = commands
            .iter()
            .zip(counts)
            .map(|(c, n)| format!("({:>3},{:>3}) {n:>3}", c[0], c[1]))
            .collect();
        let _ = writeln!(s, "  {}", cells.join("   "));
    }
    let _ = writeln!(
        s,
        "\n{} situations seen (those with a non-null Q)\n\
         code: bit k set when sensor k+1 reads >= 0.2 (sensors 8..1 shown); greedy: the first of \
         the row's maxima, an untried action counting 0",
        t.situations.len()
    );
    let _ = writeln!(
        s,
        "  {:>4}  {:>8}  {:>8}  {:>11}  {:>7}",
        "code", "sensors", "non-null", "greedy", "Q"
    );
    for row in &t.situations {
        let _ = writeln!(
            s,
            "  {:>4}  {:08b}  {:>8}  ({:>3}, {:>3})  {:>+7.3}",
            row.code, row.code, row.non_null, row.command[0], row.command[1], row.q
        );
    }
}

fn map_text(s: &mut String, m: &MapSummary) {
    let _ = writeln!(
        s,
        "the {} x {} map (N1 top left): sensor weights s1..s8, action (left, right) in speed units, Q",
        m.columns, m.rows
    );
    for row in 0..m.rows {
        let cells: Vec<_> = m.neurons.iter().filter(|n| n.row == row).collect();
        let _ = writeln!(s);
        let header: Vec<String> = cells
            .iter()
            .map(|n| {
                format!(
                    "{:<32}",
                    format!(
                        "N{} ({:>3},{:>3}) Q {:+.3}",
                        n.index + 1,
                        n.command[0],
                        n.command[1],
                        n.q
                    )
                )
            })
            .collect();
        let _ = writeln!(s, "  {}", header.join("  ").trim_end());
        for half in [0..4, 4..8] {
            let line: Vec<String> = cells
                .iter()
                .map(|n| {
                    let w: Vec<String> = n.sensors[half.clone()]
                        .iter()
                        .map(|v| format!("{v:.2}"))
                        .collect();
                    format!(
                        "{:<32}",
                        format!("s{}-{}: {}", half.start + 1, half.end, w.join(" "))
                    )
                })
                .collect();
            let _ = writeln!(s, "  {}", line.join("  ").trim_end());
        }
    }
    let _ = writeln!(
        s,
        "\nmean Q {:+.3}; every neurone's Q non-negative: {}",
        m.mean_q,
        if m.all_q_non_negative { "yes" } else { "no" }
    );
}

fn layer_text(s: &mut String, layer: &LayerWeights) {
    let _ = writeln!(
        s,
        "{}: {} inputs -> {} outputs",
        layer.name,
        layer.inputs.len(),
        layer.outputs.len()
    );
    let width = 7;
    let head: Vec<String> = layer
        .inputs
        .iter()
        .map(|i| format!("{i:>width$}"))
        .collect();
    let _ = writeln!(s, "  {:>7} {}", "", head.join(""));
    for (name, row) in layer.outputs.iter().zip(&layer.weights) {
        let cells: Vec<String> = row.iter().map(|w| format!("{w:>+width$.3}")).collect();
        let _ = writeln!(s, "  {name:>7} {}", cells.join(""));
    }
    let _ = writeln!(s);
}
