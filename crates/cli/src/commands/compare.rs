//! `khepera compare`: every learner under one objective learning criterion (figures 25, 45
//! and 46), with Braitenberg and random as references.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use khepera_lab::compare::{After, Comparison, Row, Subject, compare};
use khepera_lab::learners::LearnerKind;
use khepera_lab::report::ComparisonReport;
use khepera_lab::rows;
use khepera_lab::settings::CompareSetup;

use super::cell_recording::{self, CellRecording};
use crate::args::compare::CompareArgs;
use crate::args::resolve_arena;
use crate::{output, progress};

/// `compare`'s arguments, resolved.
struct CompareSettings {
    /// Every cell's run but its seed (a forbidden-sequence file read once, here), the seeds,
    /// the comparison and the recipe.
    setup: CompareSetup,
    learners: Vec<LearnerKind>,
    json: bool,
    csv: Option<PathBuf>,
    out: Option<PathBuf>,
    /// Record every cell under `out`/mcap.
    mcap: bool,

    /// `--test-suite` and `--test-reflex`.
    suite: super::suite::SuiteTest,
}

impl CompareSettings {
    fn resolve(args: CompareArgs) -> anyhow::Result<Self> {
        let seeds =
            khepera_lab::settings::seeds(args.seed, args.runs).map_err(crate::args::flag_error)?;
        check_files(&args)?;
        let arena = resolve_arena("arena", &args.arena)?;
        let test_arena = args
            .test_arena
            .as_deref()
            .map(|name| resolve_arena("--test-arena", name))
            .transpose()?;
        let learners = parse_learners(&args.learners)?;
        if let (Some(out), true) = (&args.out, args.mcap) {
            check_recordings(&out.join(cell_recording::SUBDIRECTORY), &learners, &seeds)?;
        }
        let setup = args
            .settings()
            .resolve_in(arena, test_arena)
            .map_err(settings_error)?;
        let suite = super::suite::SuiteTest::resolve(
            &args.suite,
            std::slice::from_ref(&args.arena),
            &setup.recipe.remedies,
        )?;
        Ok(Self {
            setup,
            suite,
            learners,
            json: args.json,
            csv: args.csv,
            mcap: args.mcap,
            out: args.out,
        })
    }
}

/// A setting out of its range named as its flag is; any other error as it is.
pub(super) fn settings_error(e: khepera_lab::error::LabError) -> anyhow::Error {
    match e {
        khepera_lab::error::LabError::Config { field, reason } => {
            crate::args::flag_error(khepera_lab::settings::SettingsError { field, reason })
        }
        other => other.into(),
    }
}

/// Checks `--csv` and `--out` before the comparison: each can be written, and the CSV is
/// neither an arena file nor one of the figures `--out` receives.
fn check_files(args: &CompareArgs) -> anyhow::Result<()> {
    let figures = match &args.out {
        Some(dir) => {
            super::outputs::dir("--out", dir)?;
            khepera_plot::figures::paths(dir)
        }
        None => Vec::new(),
    };
    let mut files = super::outputs::Files::default();
    files.arena(&args.arena);
    if let Some(name) = &args.test_arena {
        files.arena_of("--test-arena", name);
    }
    files.output("--csv", args.csv.as_deref())?;
    for figure in &figures {
        files.output_in_dir("a figure of --out", figure)?;
    }
    files.distinct()
}

/// Checks the cell recordings of `compare --out DIR --mcap` under `dir` (DIR/mcap) before the
/// comparison: the directory can be written (or created), and each recording can be streamed
/// there (by its name alone while the directory does not exist).
fn check_recordings(
    dir: &std::path::Path,
    learners: &[LearnerKind],
    seeds: &[u64],
) -> anyhow::Result<()> {
    super::outputs::dir("--out", dir)?;
    let subjects = learners
        .iter()
        .map(|&k| Subject::Learner(k))
        .chain(khepera_lab::compare::REFERENCES.map(Subject::Reference));
    let exists = dir.is_dir();
    for subject in subjects {
        for &seed in seeds {
            let path = cell_recording::path_of(dir, subject, seed);
            match exists {
                true => super::outputs::recording("--out --mcap", &path)?,
                false => super::outputs::name("--out --mcap", &path)?,
            }
        }
    }
    Ok(())
}

fn parse_learners(list: &str) -> anyhow::Result<Vec<LearnerKind>> {
    if list.trim() == "all" {
        return Ok(LearnerKind::ALL.to_vec());
    }
    let mut learners = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        if name == "all" {
            bail!(
                "--learners {list}: `all` stands alone (it means every learner); give either \
                 `all` or a comma-separated list of names"
            );
        }
        let Some(kind) = LearnerKind::from_name(name) else {
            let names: Vec<&str> = LearnerKind::ALL.iter().map(|k| k.name()).collect();
            bail!(
                "unknown learner `{name}` (expected `all` or some of {})",
                names.join(", ")
            );
        };
        if !learners.contains(&kind) {
            learners.push(kind);
        }
    }
    if learners.is_empty() {
        bail!("--learners needs at least one learner");
    }
    Ok(learners)
}

/// Runs the comparison and prints it.
pub fn execute(args: CompareArgs) -> anyhow::Result<()> {
    let settings = CompareSettings::resolve(args)?;
    let mut base = settings.setup.base.clone();
    settings.suite.apply(&mut base);
    let cells = (settings.learners.len() + khepera_lab::compare::REFERENCES.len())
        * settings.setup.seeds.len();
    let bar = progress::bar(cells as u64, "comparing (runs)");
    let started = Instant::now();
    let recordings = match (&settings.out, settings.mcap) {
        (Some(dir), true) => {
            let dir = dir.join(cell_recording::SUBDIRECTORY);
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            Some(dir)
        }
        _ => None,
    };
    let comparison = compare(
        &base,
        &settings.learners,
        &settings.setup.seeds,
        &settings.setup.config,
        &|| bar.inc(1),
        &|| {},
        &|subject, seed| match &recordings {
            Some(dir) => CellRecording::create(dir, &base, &settings.setup.config, subject, seed)
                .map(|r| Some(r.boxed())),
            None => Ok(None),
        },
    )?;
    bar.finish_and_clear();
    let suites = settings.suite.of_comparison(&base, &comparison)?;
    let wall = started.elapsed().as_secs_f64();
    let timing = format!(
        "wall time {wall:.1} s on {} threads; {} simulated control steps ({:.0} steps/s)",
        rayon::current_num_threads(),
        comparison.total_steps,
        comparison.total_steps as f64 / wall.max(1e-9)
    );
    if let Some(path) = &settings.csv {
        khepera_files::write_atomic(path, &csv(&comparison)?)
            .with_context(|| format!("cannot write --csv {}", path.display()))?;
    }
    let figures = match &settings.out {
        Some(dir) => {
            khepera_plot::figures::write_all(dir, &settings.setup.base.arena, &base, &comparison)?
        }
        None => Vec::new(),
    };
    if settings.json {
        output::json(&ComparisonReport {
            learner_alone: settings.suite.learner_alone(),
            suites: suites.as_deref(),
            ..ComparisonReport::new(&comparison, &settings.setup.recipe.remedies)
        })?;
        output::note(&timing)?;
    } else {
        output::print(&tables(&settings, &comparison))?;
        if let Some(text) = super::suite::compare_text(
            &comparison,
            settings.suite.learner_alone(),
            suites.as_deref(),
        ) {
            output::print(&text)?;
        }
        output::print(&timing)?;
        if let Some(path) = &settings.csv {
            output::note(&format!(
                "one row per (learner, seed) written to {}",
                path.display()
            ))?;
        }
        if let Some(dir) = &settings.out {
            output::note(&format!(
                "{} figures written to {}",
                figures.len(),
                dir.display()
            ))?;
        }
        if let Some(dir) = &recordings {
            output::note(&format!(
                "{} recordings written to {}",
                comparison.cells.len(),
                dir.display()
            ))?;
        }
    }
    Ok(())
}

/// A count or time, `never` when there is none or it is infinite.
fn finite(v: Option<f64>, precision: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.precision$}"),
        _ => "never".to_string(),
    }
}

fn memory_cell(row: &Row) -> String {
    match row.memory {
        None => "-".to_string(),
        Some(m) if row.memory_is_table => format!("{m:.1} %"),
        Some(m) => format!("{m:.0} conn."),
    }
}

/// A row's mean distance as a share of the Braitenberg vehicle's in the same tests.
fn travel_share(a: &After) -> String {
    // A share of nothing, or of a backward travel, means nothing.
    if a.reference_mm.mean <= 0.0 {
        "n/a".to_string()
    } else {
        format!("{:.2}", a.distance_mm.mean / a.reference_mm.mean)
    }
}

fn tables(settings: &CompareSettings, c: &Comparison) -> String {
    let (base, recipe) = (&settings.setup.base, &settings.setup.recipe);
    let k = &c.config.criterion;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} learners x {} seeds ({}..={}) in {}{}, budget {} real moves, exploration horizon {:?}\n\
         criterion: every {} learning moves, a frozen test of {} avoidance moves from each of the \
         {} start poses passes if L- <= {} and L+ >= {}{}\n",
        settings.learners.len(),
        c.seeds.len(),
        c.seeds[0],
        c.seeds[c.seeds.len() - 1],
        c.arena,
        match c.test_arena == c.arena {
            true => String::new(),
            false => format!(", tested in {}", c.test_arena),
        },
        c.config.budget,
        c.config.horizon,
        k.every,
        k.test_moves,
        base.test_arena.as_ref().unwrap_or(&base.arena).starts.len(),
        k.max_collisions,
        k.min_positive,
        if k.min_travel == 0.0 {
            String::new()
        } else {
            format!(
                " and its distance per run >= {} x the Braitenberg vehicle's in the same test",
                k.min_travel
            )
        },
    );
    if !base.readings.is_default() {
        let r = &base.readings;
        let _ = writeln!(
            out,
            "readings: dyna planning {:?}, cluster forward {:?}, cluster motion {:?}, cluster \
             spread {:?}, braitenberg rounding {:?}\n",
            r.dyna_planning,
            r.cluster_forward,
            r.cluster_motion,
            r.cluster_spread,
            r.braitenberg_rounding
        );
    }
    if !recipe.remedies.is_default() || !recipe.steady.is_none() {
        let _ = writeln!(out, "remedies: {}\n", recipe.summary());
    }
    if !base.readings.robot.is_default() {
        let _ = writeln!(
            out,
            "robot model: {} (docs/EPUCK.md)\n",
            base.readings.robot
        );
    }
    if base.sim != base.readings.robot.sim_config() {
        let _ = writeln!(
            out,
            "simulator noise: wheel {}, sensor gain {}, sensor offset {}\n",
            base.sim.drive.speed_noise, base.sim.sensor.gain_noise, base.sim.sensor.offset_noise
        );
    }
    let _ = writeln!(
        out,
        "{:<12} {:>24} {:>6} {:>9} {:>11} {:>9} | {:>13} {:>13} {:>13} {:>15} {:>6} {:>12}",
        "learner",
        "moves to learn [q1, q3]",
        "never",
        "updates",
        "memory",
        "time (s)",
        "L+",
        "L-",
        "G",
        "distance (mm)",
        "travel",
        "F/B/S/C"
    );
    for row in &c.rows {
        let (q, a) = (&row.moves_to_learn, &row.after);
        let reference = matches!(row.subject, Subject::Reference(_));
        let moves = match reference {
            false => format!(
                "{} [{}, {}]",
                finite(q.median, 0),
                finite(q.q1, 0),
                finite(q.q3, 0)
            ),
            true => "(reference)".to_string(),
        };
        let time = match reference {
            false => finite(row.learning_time_s, 0),
            true => "-".to_string(),
        };
        let updates = row
            .updates
            .map_or_else(|| "-".to_string(), |u| format!("{u:.0}"));
        let classes = &row.classes;
        let _ = writeln!(
            out,
            "{:<12} {:>24} {:>6} {:>9} {:>11} {:>9} | {:>13} {:>13} {:>13} {:>15} {:>6} {:>12}",
            row.subject.name(),
            moves,
            format!("{:.0} %", 100.0 * row.never),
            updates,
            memory_cell(row),
            time,
            format!("{:.3}", a.l_plus),
            format!("{:.3}", a.l_minus),
            format!("{:.2}", a.g),
            format!("{:.0}", a.distance_mm),
            travel_share(a),
            format!(
                "{}/{}/{}/{}",
                classes.forward, classes.backward, classes.small, classes.changes
            ),
        );
    }
    let _ = writeln!(
        out,
        "\nmoves to learn: median [quartiles] over seeds, never-learned counted as infinite; never: share of \
         seeds that never passed (for a reference: that fail the criterion); updates and memory: medians at \
         the passing test of the seeds that learned; time: median moves x {} s; L+, L-, G, distance (per \
         test run): mean ± std over seeds, of the passing test or the last one; travel: mean distance / the \
         Braitenberg vehicle's mean distance in the same tests ({:.0} mm per run); F/B/S/C: seeds whose test \
         moves mostly forward / mostly backward / in small movements / changes policy (figure 47: the test's \
         distance against +-{} x the vehicle's; changes: one half of the test forward, the other backward).",
        c.config.seconds_per_move,
        c.rows.first().map_or(0.0, |r| r.after.reference_mm.mean),
        khepera_lab::compare::SMALL_SHARE,
    );
    if !c.speedups.is_empty() {
        let _ = writeln!(
            out,
            "\nspeed-up over qtable (median moves of qtable / median moves of the learner; figure 46):"
        );
        for (kind, s) in &c.speedups {
            let _ = writeln!(out, "  {:<10} {s}", kind.name());
        }
        let _ = writeln!(
            out,
            "\nThese speed-ups are criterion to criterion. Figure 25's own ratios (1.65x Hamming, 1.95x clustering, 3.1x \
             Dyna-Q) divide Q-learning's 1680 s, its chosen budget of 4000 moves (2/3 of the situation-action \
             pairs, figure 13), by the others' measured times; the paper's budgets give 2x, 2x and 4x. Its \
             iteration and memory columns are counts at the budgets (`khepera train`)."
        );
    }
    out
}

/// One row per cell ([`rows::Cell`]), with a header.
fn csv(c: &Comparison) -> anyhow::Result<Vec<u8>> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows::Cell::all(c) {
        writer.serialize(row)?;
    }
    Ok(writer.into_inner()?)
}
