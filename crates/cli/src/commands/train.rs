//! `khepera train`: train a learner in the simulator, test it, and optionally save it.

use std::path::{Path, PathBuf};

use anyhow::Context;
use khepera_lab::Readings;
use khepera_lab::compare::{CompareConfig, CriterionConfig};
use khepera_lab::experiment::{
    ControllerKind, RunConfig, TrainConfig, TrainResult, run_controller, train, train_many,
};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::observer::OnLearn;
use khepera_lab::remedy::Remedies;
use khepera_lab::stats::{MeanStd, Summary};
use khepera_record::replay::RecordingObserver;
use khepera_sim::{Arena, SimConfig};
use qlearn::Memory;
use serde_json::json;

use crate::args::TrainArgs;
use crate::commands::run::{indicator_table, per_run_json};
use crate::commands::train_verdict;
use crate::{output, progress};

/// `train`'s arguments, resolved.
struct TrainSettings {
    arena: Arena,
    /// The arena of the test and the criterion's test, if not `arena`.
    test_arena: Option<Arena>,
    /// The learned criterion reported after the test.
    criterion: CompareConfig,
    kind: LearnerKind,
    train: TrainConfig,
    seeds: Vec<u64>,
    save: Option<PathBuf>,
    mcap: Option<PathBuf>,
    live: Option<khepera_record::LiveOptions>,
    record_q: bool,
    json: bool,
    sim: SimConfig,
    readings: Readings,
    remedies: Remedies,
}

impl TrainSettings {
    fn resolve(args: TrainArgs) -> anyhow::Result<Self> {
        let e = args.experiment;
        let seeds = super::outputs::seeds(e.seed, e.runs)?;
        let mut inputs: Vec<(&str, &Path)> = Vec::new();
        let arena_path = Path::new(&e.arena);
        if arena_path.is_file() {
            inputs.push(("--arena", arena_path));
        }
        if let Some(path) = args
            .test_arena
            .as_deref()
            .map(Path::new)
            .filter(|p| p.is_file())
        {
            inputs.push(("--test-arena", path));
        }
        let saves: Vec<PathBuf> = match &args.save {
            Some(path) => (0..seeds.len())
                .map(|k| run_path(path, k, seeds.len()))
                .collect(),
            None => Vec::new(),
        };
        let mut outputs: Vec<(&str, &Path)> = Vec::new();
        for path in &saves {
            super::outputs::file("--save", path)?;
            outputs.push(("--save", path));
        }
        if let Some(mcap) = &args.mcap {
            super::outputs::file("--mcap", mcap)?;
            outputs.push(("--mcap", mcap));
        }
        super::outputs::distinct(&inputs, &outputs)?;
        let arena =
            Arena::resolve(&e.arena).with_context(|| format!("cannot use arena `{}`", e.arena))?;
        let test_arena = match &args.test_arena {
            Some(name) => Some(
                Arena::resolve(name)
                    .with_context(|| format!("cannot use --test-arena `{name}`"))?,
            ),
            None => None,
        };
        if test_arena.is_some() && args.mcap.is_some() {
            anyhow::bail!(
                "--mcap records one arena, and with --test-arena the test runs in another: \
                 record the learning with `train --mcap` and the test with `run --controller \
                 model --arena {} --mcap`",
                args.test_arena.as_deref().unwrap_or_default()
            );
        }
        let criterion = CompareConfig {
            criterion: CriterionConfig {
                min_travel: args
                    .min_travel
                    .unwrap_or(CriterionConfig::default().min_travel),
                ..CriterionConfig::default()
            },
            ..CompareConfig::default()
        };
        criterion.criterion.validate()?;
        let kind = args.learner;
        if args.record_q && !matches!(kind, LearnerKind::Som | LearnerKind::SomQvec) {
            anyhow::bail!(
                "--record-q records a map's per-neurone Q (figures 43 and 44): use it with \
                 --learner som or som-qvec; `{}` has no neurones with a Q",
                kind.name()
            );
        }
        let mut sim = SimConfig::default();
        e.sim.apply(&mut sim)?;
        let mut readings = Readings::default();
        args.readings.apply(&mut readings);
        let remedies = args.remedies.remedies();
        Ok(Self {
            sim,
            readings,
            remedies,
            arena,
            test_arena,
            criterion,
            kind,
            train: TrainConfig {
                iterations: args.iterations.unwrap_or_else(|| kind.paper_budget()),
                test_moves: args.test_moves,
                ..TrainConfig::default()
            },
            seeds,
            save: args.save,
            mcap: args.mcap,
            live: args.live.options()?,
            record_q: args.record_q,
            json: e.json,
        })
    }
}

/// Trains one learner per seed, tests each, prints the summary and saves the models.
pub fn execute(args: TrainArgs) -> anyhow::Result<()> {
    let settings = TrainSettings::resolve(args)?;
    let mut base = RunConfig::new(settings.arena.clone(), settings.seeds[0]);
    base.test_arena = settings.test_arena.clone();
    base.sim = settings.sim.clone();
    base.readings = settings.readings;
    settings.remedies.apply(&mut base)?;
    let total = u64::from(settings.train.iterations) * settings.seeds.len() as u64;
    let bar = progress::bar(total, &format!("training {}", settings.kind.name()));
    let watched = settings.mcap.is_some() || settings.live.is_some();
    let (results, q_history) = if settings.record_q || watched {
        let (results, history) = train_observing(&base, &settings, &|| bar.inc(1))?;
        (results, settings.record_q.then_some(history))
    } else {
        (
            train_many(
                &base,
                settings.kind,
                &settings.seeds,
                &settings.train,
                &|| bar.inc(1),
            )?,
            None,
        )
    };
    bar.finish_and_clear();
    let saved = save_models(&settings, &results)?;
    let verdicts = train_verdict::verdicts(&base, &settings.criterion, &results)?;
    if settings.json {
        let mut out = train_json(&settings, &results, q_history.as_deref());
        out["test_arena"] = json!(base.tested_in().name);
        out["criterion"] = json!(settings.criterion.criterion);
        if !settings.remedies.is_default() {
            out["remedies"] = json!(settings.remedies);
        }
        for (run, verdict) in out["runs"]
            .as_array_mut()
            .into_iter()
            .flatten()
            .zip(&verdicts)
        {
            run["criterion"] = train_verdict::json(verdict);
        }
        output::json(&out)?;
    } else {
        output::print(&train_table(&settings, &results))?;
        let tested = base.tested_in();
        output::print(&train_verdict::line(
            &settings.criterion,
            &tested.name,
            tested.starts.len(),
            &verdicts,
        ))?;
        if settings.kind == LearnerKind::Som {
            output::print(&variant_tables(&base, &settings, &results)?)?;
        }
        for path in saved {
            output::note(&format!("model saved to {}", path.display()))?;
        }
        if let Some(path) = &settings.mcap {
            output::note(&format!(
                "recording of seed {} written to {}",
                settings.seeds[0],
                path.display()
            ))?;
        }
    }
    Ok(())
}

/// The file of run `k` of `runs`: `path` itself for a single run, `stem-run{k}.ext` otherwise.
fn run_path(path: &Path, k: usize, runs: usize) -> PathBuf {
    if runs == 1 {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-run{}.{}", k + 1, ext.to_string_lossy()),
        None => format!("{stem}-run{}", k + 1),
    };
    path.with_file_name(name)
}

fn save_models(
    settings: &TrainSettings,
    results: &[(AnyLearner, TrainResult)],
) -> anyhow::Result<Vec<PathBuf>> {
    let Some(path) = &settings.save else {
        return Ok(Vec::new());
    };
    let mut saved = Vec::new();
    for (k, (learner, _)) in results.iter().enumerate() {
        let target = run_path(path, k, results.len());
        learner.save(&target)?;
        saved.push(target);
    }
    Ok(saved)
}

fn memory_json(memory: Memory) -> serde_json::Value {
    match memory {
        Memory::Table { non_null, entries } => {
            json!({"kind": "table", "non_null": non_null, "entries": entries, "non_null_percent": memory.figure()})
        }
        Memory::Connections(n) => json!({"kind": "connections", "connections": n}),
    }
}

/// Every neurone's Q after each learning move of one run (figure 43).
type QHistory = Vec<Vec<f32>>;

/// The trained learners with their results, one per seed in seed order.
type Trained = Vec<(AnyLearner, TrainResult)>;

/// [`train_many`], watching the runs: with `--record-q`, every neurone's Q after each learning
/// move of every run; with `--mcap` or `--live`, the first seed's run recorded as it runs. In parallel, one
/// learner per seed, results in seed order (the runs are those of `train_many`).
fn train_observing(
    base: &RunConfig,
    settings: &TrainSettings,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<(Trained, Vec<QHistory>)> {
    use rayon::prelude::*;
    let runs = settings
        .seeds
        .par_iter()
        .enumerate()
        .map(|(k, &seed)| {
            let mut config = base.clone();
            config.seed = seed;
            let mut learner = config.build_learner(settings.kind, seed, settings.train.iterations);
            let mut history = QHistory::new();
            let mut ticks = OnLearn(|_: &AnyLearner, _: &_| progress());
            let mut q_curves = OnLearn(|l: &AnyLearner, _: &_| {
                if let (true, Some(q)) = (settings.record_q, l.neuron_q_values()) {
                    history.push(q.to_vec());
                }
            });
            let path = settings.mcap.as_deref();
            let recorded = k == 0 && (path.is_some() || settings.live.is_some());
            let result = match recorded {
                true => {
                    let extra = json!({"command": "train", "learner": settings.kind.name(),
                        "train": settings.train, "runs": settings.seeds.len()});
                    let note = format!(
                        "khepera train: the first run (seed {seed}), {} learning moves then {} \
                         test moves",
                        settings.train.iterations, settings.train.test_moves
                    );
                    let mut recorder = super::trace::open_outputs(
                        path,
                        settings.live.as_ref(),
                        &config,
                        "train",
                        &note,
                        extra,
                    )?;
                    let start = config.placed_start()?;
                    let recording =
                        RecordingObserver::new(&mut recorder, settings.kind.name(), &start)?;
                    let result = train(
                        &config,
                        &mut learner,
                        &settings.train,
                        &mut (recording, (&mut q_curves, &mut ticks)),
                    )?;
                    super::trace::finish_recorder(recorder, path)?;
                    result
                }
                false => train(
                    &config,
                    &mut learner,
                    &settings.train,
                    &mut (&mut q_curves, &mut ticks),
                )?,
            };
            Ok(((learner, result), history))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(runs.into_iter().unzip())
}

/// For the map learners: in how many runs every neurone ends with a non-negative Q (section 6.2: "the
/// Q values become positive for all neurones"), and of how many. `None` for other learners.
fn q_non_negative(results: &[(AnyLearner, TrainResult)]) -> Option<(usize, usize)> {
    let finals: Option<Vec<_>> = results.iter().map(|(l, _)| l.neuron_q_values()).collect();
    let finals = finals?;
    Some((
        finals
            .iter()
            .filter(|q| q.iter().all(|&v| v >= 0.0))
            .count(),
        finals.len(),
    ))
}

fn train_json(
    settings: &TrainSettings,
    results: &[(AnyLearner, TrainResult)],
    q_history: Option<&[QHistory]>,
) -> serde_json::Value {
    let tests: Vec<_> = results.iter().map(|(_, r)| &r.test.indicators).collect();
    let runs: Vec<_> = results
        .iter()
        .enumerate()
        .map(|(k, (learner, r))| {
            let mut run = per_run_json(&r.test);
            run["learning"] = per_run_json(&r.learning);
            run["updates"] = json!(r.updates);
            run["memory"] = memory_json(r.memory);
            if let Some(q) = learner.neuron_q_values() {
                run["final_q"] = json!(q);
                run["all_q_non_negative"] = json!(q.iter().all(|&v| v >= 0.0));
            }
            if let Some(history) = q_history.and_then(|h| h.get(k)) {
                let mean: Vec<f32> = history
                    .iter()
                    .map(|q| q.iter().sum::<f32>() / q.len().max(1) as f32)
                    .collect();
                run["neuron_q"] = json!(history);
                run["mean_q"] = json!(mean);
            }
            run
        })
        .collect();
    let mut out = json!({
        "learner": settings.kind.name(),
        "arena": settings.arena.name,
        "iterations": settings.train.iterations,
        "test_moves": settings.train.test_moves,
        "memory": MeanStd::of(results.iter().map(|(_, r)| f64::from(r.memory.figure()))),
        "runs": runs,
        "summary": Summary::of(tests.iter().copied()),
    });
    if let Some((good, runs)) = q_non_negative(results) {
        out["q_non_negative"] =
            json!({"runs": good, "of": runs, "share": good as f64 / runs.max(1) as f64});
    }
    out
}

/// After the literal Q-KOHON's table: the random controller's L- on the same seeds, what stops
/// the literal learner, and `som-qvec` trained and tested the same way, so that one command shows
/// the paper's learner, the finding and the variant that learns.
fn variant_tables(
    base: &RunConfig,
    settings: &TrainSettings,
    literal: &[(AnyLearner, TrainResult)],
) -> anyhow::Result<String> {
    use rayon::prelude::*;
    let variant_kind = LearnerKind::SomQvec;
    let bar = progress::bar(
        u64::from(settings.train.iterations) * settings.seeds.len() as u64,
        &format!("training {}", variant_kind.name()),
    );
    let variant = train_many(
        base,
        variant_kind,
        &settings.seeds,
        &settings.train,
        &|| bar.inc(1),
    )?;
    bar.finish_and_clear();
    // As tests/learning.rs: the random controller for twice the test's avoidance moves in
    // control steps (L- is a rate).
    let random = settings
        .seeds
        .par_iter()
        .map(|&seed| {
            // Where the learners were tested.
            let mut config = RunConfig::new(base.tested_in().clone(), seed);
            config.sim = base.sim.clone();
            let mut controller = ControllerKind::Random.build(seed);
            run_controller(
                &config,
                2 * settings.train.test_moves,
                controller.as_mut(),
                &mut (),
            )
            .map(|r| f64::from(r.indicators.l_minus()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let random = MeanStd::of(random);
    let test_l_minus =
        |r: &[(AnyLearner, TrainResult)]| Summary::of(r.iter().map(|(_, r)| &r.test.indicators));
    let variant_settings = TrainSettings {
        kind: variant_kind,
        arena: settings.arena.clone(),
        test_arena: settings.test_arena.clone(),
        criterion: settings.criterion,
        sim: settings.sim.clone(),
        readings: settings.readings,
        remedies: settings.remedies.clone(),
        train: settings.train,
        seeds: settings.seeds.clone(),
        save: None,
        mcap: None,
        live: None,
        record_q: false,
        json: false,
    };
    let half = 0.5 * random.mean;
    let verdict = |r: &[(AnyLearner, TrainResult)]| {
        let l_minus = test_l_minus(r).l_minus.mean;
        let side = if l_minus <= half { "within" } else { "above" };
        format!("test L- {l_minus:.3}, {side} half the random controller's ({half:.3})")
    };
    Ok(format!(
        "\nthe random controller on the same seeds ({} control steps): L- {random:.3}\n\n\
         the literal Q-KOHON: {}.\n\
         Most of its neurones never win an update, and a neurone's motor weights copy the last\n\
         action performed, punished or not (docs/REPRODUCTION.md).\n\
         {} replaces those two rules: each neurone holds a Q value per action, and a situation\n\
         no neurone matches gets a neurone of its own (figure 48). On the same seeds:\n\n{}\n\n\
         {}: {}.\n\
         `khepera compare --learners som,som-qvec` measures both against the learned criterion.",
        2 * settings.train.test_moves,
        verdict(literal),
        variant_kind.name(),
        train_table(&variant_settings, &variant),
        variant_kind.name(),
        verdict(&variant),
    ))
}

fn train_table(settings: &TrainSettings, results: &[(AnyLearner, TrainResult)]) -> String {
    let test = Summary::of(results.iter().map(|(_, r)| &r.test.indicators));
    let learning = Summary::of(results.iter().map(|(_, r)| &r.learning.indicators));
    let memory = MeanStd::of(results.iter().map(|(_, r)| f64::from(r.memory.figure())));
    let updates = MeanStd::of(results.iter().map(|(_, r)| r.updates as f64));
    let memory_line = match results.first().map(|(_, r)| r.memory) {
        Some(Memory::Table { entries, .. }) => {
            format!("non-null Q values: {memory:.1} % of {entries}")
        }
        Some(Memory::Connections(n)) => format!("memory: {n} connections"),
        None => String::new(),
    };
    let q_line = match q_non_negative(results) {
        Some((good, runs)) => format!(
            "every neurone's Q non-negative at the end of learning (section 6.2): {good} of {runs} \
             seeds ({:.0} %)\n",
            100.0 * good as f64 / runs.max(1) as f64
        ),
        None => String::new(),
    };
    format!(
        "{} ({}) in {}{}: {} runs (seeds {}..={})\n\
         learning: {} moves per run, {updates:.0} learning updates, {memory_line}\n\
         {q_line}\
         during learning: L+ {:.3}, L- {:.3}\n\n\
         after learning: {} avoidance moves, exploration off\n{}",
        settings.kind.name(),
        settings.kind.description(),
        settings.arena.name,
        match &settings.test_arena {
            Some(a) => format!(", tested in {}", a.name),
            None => String::new(),
        },
        settings.seeds.len(),
        settings.seeds[0],
        settings.seeds[settings.seeds.len() - 1],
        settings.train.iterations,
        learning.l_plus,
        learning.l_minus,
        settings.train.test_moves,
        indicator_table(&test),
    )
}
