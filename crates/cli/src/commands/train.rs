//! `khepera train`: train a learner in the simulator, test it, and optionally save it.

use std::path::{Path, PathBuf};

use anyhow::Context;
use khepera_lab::experiment::{RunConfig, TrainResult};
use khepera_lab::inspect::MemoryDescription;
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::observer::OnLearn;
use khepera_lab::report::TrainReport;
use khepera_lab::runs::{train, train_many};
use khepera_lab::settings::TrainCommandSetup;
use khepera_record::replay::RecordingObserver;

use crate::args::TrainArgs;
use crate::commands::run::indicator_table;
use crate::commands::{train_forward, train_verdict};
use crate::{output, progress};

/// `train`'s arguments, resolved.
struct TrainSettings {
    /// Every run's configuration but its seed (a forbidden-sequence file read once, here), the
    /// seeds, the training, the learned criterion reported after the test and the recipe.
    setup: TrainCommandSetup,
    kind: LearnerKind,
    save: Option<PathBuf>,
    mcap: Option<PathBuf>,
    live: Option<khepera_record::LiveOptions>,
    record_q: bool,
    json: bool,
    suite: super::suite::SuiteSettings,
}

impl TrainSettings {
    fn resolve(args: TrainArgs) -> anyhow::Result<Self> {
        let settings = args.settings();
        let e = &args.experiment;
        if let Some(path) = &args.save {
            // Before `stem-run2.kmodel` is derived from it: `DIR/` or `.` names no file.
            super::outputs::name("--save", path)?;
        }
        let saves: Vec<PathBuf> = match &args.save {
            Some(path) => {
                let runs = e.runs as usize;
                (0..runs).map(|k| run_path(path, k, runs)).collect()
            }
            None => Vec::new(),
        };
        let mut files = super::outputs::Files::default();
        files.arena(&e.arena);
        if let Some(test_arena) = &args.test_arena {
            files.arena_of("--test-arena", test_arena);
        }
        for path in &saves {
            files.output("--save", Some(path))?;
        }
        files.recording("--mcap", args.mcap.as_deref())?;
        files.distinct()?;
        let arena = e.resolve_arena()?;
        let test_arena = args
            .test_arena
            .as_deref()
            .map(|name| crate::args::resolve_arena("--test-arena", name))
            .transpose()?;
        if test_arena.is_some() && args.mcap.is_some() {
            anyhow::bail!(
                "--mcap records one arena, and with --test-arena the test runs in another: \
                 record the learning with `train --mcap` and the test with `run --controller \
                 model --arena {} --mcap`",
                args.test_arena.as_deref().unwrap_or_default()
            );
        }
        let kind = args.learner;
        if args.record_q && !matches!(kind, LearnerKind::Som | LearnerKind::SomQvec) {
            anyhow::bail!(
                "--record-q records a map's per-neurone Q (figures 43 and 44): use it with \
                 --learner som or som-qvec; `{}` has no neurones with a Q",
                kind.name()
            );
        }
        let setup = settings
            .resolve_in(kind, arena, test_arena)
            .map_err(super::compare::settings_error)?;
        let live = args.live.options()?;
        let suite = super::suite::SuiteSettings::resolve(
            &args.suite,
            &e.arena,
            &setup.recipe.remedies,
            setup.recipe.learning,
            args.mcap.is_some() || live.is_some(),
        )?;
        Ok(Self {
            setup,
            suite,
            kind,
            save: args.save,
            mcap: args.mcap,
            live,
            record_q: args.record_q,
            json: e.json,
        })
    }

    /// The report of `results`, trained with these settings.
    fn report(&self, results: &[(AnyLearner, TrainResult)], q: Option<&[QHistory]>) -> TrainReport {
        self.report_of(self.kind, results, q)
    }

    /// The report of `results` of `kind`, trained with these settings.
    fn report_of(
        &self,
        kind: LearnerKind,
        results: &[(AnyLearner, TrainResult)],
        q: Option<&[QHistory]>,
    ) -> TrainReport {
        let base = &self.setup.base;
        TrainReport::new(
            kind,
            (&base.arena.name, &base.tested_in().name),
            &self.setup.train,
            results,
            q,
        )
        .taught_with(&self.setup.recipe.remedies)
    }
}

/// Trains one learner per seed, tests each, prints the summary and saves the models.
pub fn execute(args: TrainArgs) -> anyhow::Result<()> {
    let settings = TrainSettings::resolve(args)?;
    let mut base = settings.setup.base.clone();
    // The report needs only each phase's final indicators: memory stays flat in the run's length.
    base.keep_curve = false;
    settings.suite.apply(&mut base);
    // The recording and the live view of the first run, opened (the port bound) before any run
    // starts.
    let recorder = open_recorder(&base, &settings)?;
    let recording = std::sync::Mutex::new(None);
    let total = u64::from(settings.setup.train.iterations) * settings.setup.seeds.len() as u64;
    let bar = progress::bar(total, &format!("training {}", settings.kind.name()));
    let (results, q_history) = if settings.record_q || recorder.is_some() {
        let (results, history) =
            train_observing(&base, &settings, recorder, &recording, &|| bar.inc(1))?;
        (results, settings.record_q.then_some(history))
    } else {
        (
            train_many(
                &base,
                settings.kind,
                &settings.setup.seeds,
                &settings.setup.train,
                &|| bar.inc(1),
            )?,
            None,
        )
    };
    bar.finish_and_clear();
    let saved = save_models(&settings, &results)?;
    let verdicts = train_verdict::verdicts(&base, &settings.setup.criterion, &results)?;
    // The models written and the verdicts in, the recording is renamed over `--mcap`.
    if let Some(partial) = recording.into_inner().ok().flatten() {
        partial
            .commit()
            .context("cannot rename the finished recording")?;
    }
    let report = settings
        .report(&results, q_history.as_deref())
        .judged(settings.setup.criterion.criterion, &verdicts);
    let report = settings
        .suite
        .judged(report, &base, &results, &settings.setup.train)?;
    if settings.json {
        output::json(&report)?;
    } else {
        let tested = base.tested_in();
        let main_job = settings.kind == LearnerKind::Som
            && settings.setup.recipe.remedies.is_default()
            && settings.setup.recipe.steady.is_none();
        if main_job {
            let passed = verdicts.iter().filter(|v| v.passed).count();
            output::print(&train_forward::literal_finding(&report, passed))?;
            output::print(&train_forward::forward_tables(
                &base,
                &settings.setup.seeds,
                settings.setup.train.iterations,
            )?)?;
            if let Some(text) = super::suite::text(&report) {
                output::print(&text)?;
            }
        } else {
            output::print(&train_table(&report))?;
            if let Some(text) = super::suite::text(&report) {
                output::print(&text)?;
            }
            output::print(&train_verdict::line(
                &settings.setup.criterion,
                &tested.name,
                tested.starts.len(),
                &verdicts,
            ))?;
        }
        for path in saved {
            output::note(&format!("model saved to {}", path.display()))?;
        }
        if let Some(path) = &settings.mcap {
            output::written("recording", settings.setup.seeds[0], path)?;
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

/// Saves every run's model ([`khepera_files::write_all_atomic`]: a failed write leaves every
/// file as it was; all are written before any is renamed).
fn save_models(
    settings: &TrainSettings,
    results: &[(AnyLearner, TrainResult)],
) -> anyhow::Result<Vec<PathBuf>> {
    let Some(path) = &settings.save else {
        return Ok(Vec::new());
    };
    let mut files = Vec::with_capacity(results.len());
    for (k, (learner, _)) in results.iter().enumerate() {
        let target = run_path(path, k, results.len());
        let bytes = learner
            .to_bytes_for(settings.setup.base.readings.robot)
            .with_context(|| format!("cannot encode the model for {}", target.display()))?;
        files.push((target, bytes));
    }
    let all: Vec<(&Path, &[u8])> = files
        .iter()
        .map(|(p, b)| (p.as_path(), b.as_slice()))
        .collect();
    khepera_files::write_all_atomic(&all)?;
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

/// Every neurone's Q after each learning move of one run (figure 43).
type QHistory = Vec<Vec<f32>>;

/// The trained learners with their results, one per seed in seed order.
type Trained = Vec<(AnyLearner, TrainResult)>;

/// The recorder of the first seed's run, with `--mcap` or `--live`.
fn open_recorder(
    base: &RunConfig,
    settings: &TrainSettings,
) -> anyhow::Result<Option<khepera_record::Recorder>> {
    let path = settings.mcap.as_deref();
    if path.is_none() && settings.live.is_none() {
        return Ok(None);
    }
    let seed = settings.setup.seeds[0];
    let mut config = base.clone();
    config.seed = seed;
    let command = khepera_record::CommandSettings::Train {
        learner: settings.kind.name().to_owned(),
        train: settings.setup.train,
        runs: settings.setup.seeds.len(),
    };
    let note = format!(
        "khepera train: the first run (seed {seed}), {} learning moves then {} test moves",
        settings.setup.train.iterations, settings.setup.train.test_moves
    );
    let recorder =
        super::trace::open_outputs(path, settings.live.as_ref(), &config, &note, command)?;
    Ok(Some(recorder))
}

/// [`train_many`], watching the runs: with `--record-q`, every neurone's Q after each learning
/// move of every run; with `recorder` (`--mcap`, `--live`), the first seed's run recorded as it
/// runs, finished into `finished` (its partial file, renamed by the caller). In parallel, one
/// learner per seed, results in seed order (the runs are those of `train_many`).
fn train_observing(
    base: &RunConfig,
    settings: &TrainSettings,
    recorder: Option<khepera_record::Recorder>,
    finished: &std::sync::Mutex<Option<khepera_files::PartialFile>>,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<(Trained, Vec<QHistory>)> {
    use rayon::prelude::*;
    let recorder = std::sync::Mutex::new(recorder);
    let runs = settings
        .setup
        .seeds
        .par_iter()
        .enumerate()
        .map(|(k, &seed)| {
            let mut config = base.clone();
            config.seed = seed;
            let mut learner =
                config.build_learner(settings.kind, seed, settings.setup.train.iterations);
            let mut history = QHistory::new();
            let mut ticks = OnLearn(|_: &AnyLearner, _: &_| progress());
            let mut q_curves = OnLearn(|l: &AnyLearner, _: &_| {
                if let (true, Some(q)) = (settings.record_q, l.neuron_q_values()) {
                    history.push(q.to_vec());
                }
            });
            let first = match k {
                0 => recorder.lock().ok().and_then(|mut r| r.take()),
                _ => None,
            };
            let result = match first {
                Some(mut recorder) => {
                    let recording =
                        RecordingObserver::of_run(&mut recorder, settings.kind.name(), &config)?;
                    let result = train(
                        &config,
                        &mut learner,
                        &settings.setup.train,
                        &mut (recording, (&mut q_curves, &mut ticks)),
                    )?;
                    let partial = super::trace::finish_partial(recorder, settings.mcap.as_deref())?;
                    if let Ok(mut slot) = finished.lock() {
                        *slot = partial;
                    }
                    result
                }
                None => train(
                    &config,
                    &mut learner,
                    &settings.setup.train,
                    &mut (&mut q_curves, &mut ticks),
                )?,
            };
            Ok(((learner, result), history))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(runs.into_iter().unzip())
}

/// The text of a training report.
fn train_table(report: &TrainReport) -> String {
    let learning = report.learning_summary();
    let updates = report.updates();
    let memory = report.memory;
    let memory_line = match report.runs.first().map(|r| r.memory) {
        Some(MemoryDescription::Table { entries, .. }) => {
            format!("non-null Q values: {memory:.1} % of {entries}")
        }
        Some(MemoryDescription::Connections { connections }) => {
            format!("memory: {connections} connections")
        }
        None => String::new(),
    };
    let q_line = match report.q_non_negative {
        Some(q) => format!(
            "every neurone's Q non-negative at the end of learning (section 6.2): {} of {} \
             seeds ({:.0} %)\n",
            q.runs,
            q.of,
            100.0 * q.share
        ),
        None => String::new(),
    };
    let seed = |r: Option<&khepera_lab::report::TrainRunReport>| r.map_or(0, |r| r.test.seed);
    format!(
        "{} ({}) in {}{}: {} runs (seeds {}..={})\n\
         learning: {} moves per run, {updates:.0} learning updates, {memory_line}\n\
         {q_line}\
         during learning: L+ {:.3}, L- {:.3}\n\n\
         after learning: {} avoidance moves, exploration off\n{}",
        report.learner.name(),
        report.learner.description(),
        report.arena,
        match report.test_arena == report.arena {
            true => String::new(),
            false => format!(", tested in {}", report.test_arena),
        },
        report.runs.len(),
        seed(report.runs.first()),
        seed(report.runs.last()),
        report.iterations,
        learning.l_plus,
        learning.l_minus,
        report.test_moves,
        indicator_table(&report.summary),
    )
}
