//! `khepera run`: seeded runs of a fixed controller or a saved model.

use std::path::PathBuf;

use anyhow::{Context, bail};
use khepera_lab::experiment::{ControllerKind, RunConfig, RunResult};
use khepera_lab::learners::AnyLearner;
use khepera_lab::readings::Readings;
use khepera_lab::reflex::Reflex;
use khepera_lab::report::{ModelReport, RunReport, RunsReport};
use khepera_lab::runs::{run_controller, run_learner};
use khepera_lab::stats::Summary;
use khepera_record::CommandSettings;
use khepera_record::replay::{record_controller, record_learner};
use qlearn::Controller;

use crate::args::{ControllerArg, RunArgs};
use crate::output;

/// The avoidance controller of a run.
enum ControllerSource {
    /// A fixed controller.
    Fixed(ControllerKind),
    /// A saved learner, run greedily.
    Model { learner: AnyLearner, path: PathBuf },
}

impl ControllerSource {
    fn name(&self) -> String {
        match self {
            Self::Fixed(kind) => kind.name().to_string(),
            Self::Model { learner, .. } => format!("model ({})", learner.kind().name()),
        }
    }

    fn json_name(&self) -> &'static str {
        match self {
            Self::Fixed(kind) => kind.name(),
            Self::Model { .. } => "model",
        }
    }

    /// The saved model, as reports name it.
    fn model(&self) -> Option<ModelReport> {
        match self {
            Self::Fixed(_) => None,
            Self::Model { learner, path } => Some(ModelReport {
                path: path.clone(),
                learner: learner.kind(),
            }),
        }
    }

    fn build(&self, seed: u64, readings: &Readings) -> Box<dyn Controller + Send> {
        match self {
            Self::Fixed(kind) => kind.build_with(seed, readings),
            Self::Model { learner, .. } => Box::new(learner.clone()),
        }
    }
}

/// `run`'s arguments, resolved.
struct RunSettings {
    /// Every run's configuration but its seed: the arena, the simulator, the readings and the
    /// remedies (a forbidden-sequence file read once, here).
    base: RunConfig,
    controller: ControllerSource,
    steps: u32,
    seeds: Vec<u64>,
    json: bool,
    trace: Option<PathBuf>,
    mcap: Option<PathBuf>,
    live: Option<khepera_record::LiveOptions>,
}

impl RunSettings {
    fn resolve(args: RunArgs) -> anyhow::Result<Self> {
        let seeds = khepera_lab::settings::seeds(args.experiment.seed, args.experiment.runs)
            .map_err(crate::args::flag_error)?;
        let settings = args.settings(seeds.clone());
        let e = args.experiment;
        let mut files = super::outputs::Files::default();
        files.input("--model", args.model.as_deref());
        files.arena(&e.arena);
        files.output("--trace", args.trace.as_deref())?;
        files.recording("--mcap", args.mcap.as_deref())?;
        files.distinct()?;
        let controller = match (args.controller, args.model) {
            (ControllerArg::Braitenberg, None) => {
                ControllerSource::Fixed(ControllerKind::Braitenberg)
            }
            (ControllerArg::Random, None) => ControllerSource::Fixed(ControllerKind::Random),
            (ControllerArg::Model, Some(path)) => {
                let learner =
                    AnyLearner::load_for(&path, e.sim.robot_model, args.allow_other_robot)
                        .context("cannot load the model")?;
                ControllerSource::Model { learner, path }
            }
            (ControllerArg::Model, None) => {
                bail!("--controller model needs --model FILE (from `khepera train --save`)")
            }
            (_, Some(_)) => bail!("--model goes with --controller model"),
        };
        let arena = e.resolve_arena()?;
        if settings.remedies.explicit_reflex()
            && !matches!(controller, ControllerSource::Model { .. })
        {
            bail!("--reflexes relieves a learner: use it with --controller model --model FILE");
        }
        let setup = settings
            .resolve_in(arena)
            .map_err(super::compare::settings_error)?;
        let (mut base, recipe) = (setup.base, setup.recipe);
        let (readings, remedies) = (base.readings, &recipe.remedies);
        // The report needs only the final indicators: memory stays flat however long the run.
        base.keep_curve = false;
        let controller = match controller {
            ControllerSource::Model { learner, path } => ControllerSource::Model {
                learner: remedies
                    .reflexes
                    .wrap_steady(learner, &readings, recipe.steady, 0),
                path,
            },
            fixed => fixed,
        };
        Ok(Self {
            base,
            controller,
            steps: settings.steps,
            seeds,
            json: e.json,
            trace: args.trace,
            mcap: args.mcap,
            live: args.live.options()?,
        })
    }
}

/// Runs the controller once per seed and prints the indicators.
pub fn execute(args: RunArgs) -> anyhow::Result<()> {
    let settings = RunSettings::resolve(args)?;
    let mut results = Vec::with_capacity(settings.seeds.len());
    // The first run's finished recording, renamed over `--mcap` once every output is written.
    let mut recording = None;
    for (k, &seed) in settings.seeds.iter().enumerate() {
        let mut config = settings.base.clone();
        config.seed = seed;
        config.record_trace = k == 0 && settings.trace.is_some();
        let mut controller = settings.controller.build(seed, &config.readings);
        let recorded = k == 0 && (settings.mcap.is_some() || settings.live.is_some());
        let result = match recorded {
            true => {
                let (result, partial) = record_first(&settings, &config, controller.as_mut())?;
                recording = partial;
                result
            }
            // A relieved model runs as a learner, so that the reflex's moves are counted (the
            // same moves as run as a controller).
            false => match &settings.controller {
                ControllerSource::Model { learner, .. } if config.reflexes != Reflex::None => {
                    run_learner(&config, settings.steps, &mut learner.clone(), &mut ())?
                }
                _ => run_controller(&config, settings.steps, controller.as_mut(), &mut ())?,
            },
        };
        results.push(result);
    }
    if let (Some(path), Some(first)) = (&settings.trace, results.first()) {
        let title = format!(
            "{} in {}: {} steps, seed {}",
            settings.controller.name(),
            settings.base.arena.name,
            settings.steps,
            first.seed
        );
        khepera_plot::trace_svg::write_trace(path, &settings.base.arena, &first.trace, &title)?;
    }
    if let Some(partial) = recording {
        partial
            .commit()
            .context("cannot rename the finished recording")?;
    }
    let report = RunsReport {
        controller: settings.controller.json_name(),
        model: settings.controller.model(),
        arena: settings.base.arena.name.clone(),
        steps: settings.steps,
        runs: results.iter().map(RunReport::from).collect(),
        summary: Summary::of(results.iter().map(|r| &r.indicators)),
        reflex_share: None,
    };
    let report = RunsReport {
        reflex_share: khepera_lab::report::reflex_share(&report.runs),
        ..report
    };
    if settings.json {
        output::json(&report)?;
    } else {
        output::print(&run_table(&report))?;
        if let Some(share) = report.reflex_share {
            output::print(&format!(
                "the reflex chose {:.1} % of the avoidance moves (mean over runs, std {:.1})",
                100.0 * share.mean,
                100.0 * share.std
            ))?;
        }
        let first = settings.seeds[0];
        if let Some(path) = &settings.trace {
            output::written("trace", first, path)?;
        }
        if let Some(path) = &settings.mcap {
            output::written("recording", first, path)?;
        }
    }
    Ok(())
}

/// The first seed's run, recorded (`--mcap`) or served (`--live`) as it runs; the recording
/// finished in its partial file, for the caller to rename.
fn record_first(
    settings: &RunSettings,
    config: &RunConfig,
    controller: &mut dyn Controller,
) -> anyhow::Result<(RunResult, Option<khepera_files::PartialFile>)> {
    let path = settings.mcap.as_deref();
    let command = CommandSettings::Run {
        controller: settings.controller.json_name().to_owned(),
        model: settings.controller.model(),
        steps: settings.steps,
        runs: settings.seeds.len(),
    };
    let note = format!(
        "khepera run: the first run (seed {}), {} control steps",
        config.seed, settings.steps
    );
    let mut recorder =
        super::trace::open_outputs(path, settings.live.as_ref(), config, &note, command)?;
    let name = settings.controller.name();
    // A relieved model runs as a learner, as unrecorded, so that the reflex's moves are counted.
    let result = match &settings.controller {
        ControllerSource::Model { learner, .. } if config.reflexes != Reflex::None => {
            let mut learner = learner.clone();
            record_learner(config, settings.steps, &mut learner, &name, &mut recorder)?
        }
        _ => record_controller(config, settings.steps, controller, &name, &mut recorder)?,
    };
    let partial = super::trace::finish_partial(recorder, path)?;
    Ok((result, partial))
}

fn run_table(report: &RunsReport) -> String {
    let seed = |r: Option<&RunReport>| r.map_or(0, |r| r.seed);
    format!(
        "{} in {}: {} runs of {} control steps (seeds {}..={})\n\n{}",
        report.controller_name(),
        report.arena,
        report.runs.len(),
        report.steps,
        seed(report.runs.first()),
        seed(report.runs.last()),
        indicator_table(&report.summary)
    )
}

/// The paper's four indicators as a small mean ± std table.
pub fn indicator_table(s: &Summary) -> String {
    format!(
        "{:<28} {:>18}\n{:<28} {:>18}\n{:<28} {:>18}\n{:<28} {:>18}\n{:<28} {:>18}",
        "indicator (over runs)",
        "mean ± std",
        "L+  avoiding moves / t",
        format!("{:.3}", s.l_plus),
        "L-  collision moves / t",
        format!("{:.3}", s.l_minus),
        "G   nearest approach / t",
        format!("{:.3}", s.g),
        "distance covered (mm)",
        format!("{:.0}", s.distance_mm),
    )
}
