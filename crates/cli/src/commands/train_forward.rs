//! The end of the main job (`khepera train --learner som`): the literal Q-KOHON's finding in a
//! few lines, then the better of the Q-KOHON family (`som`, `som-qvec`) learned under the
//! forward recipe (learning through its arenas), beside the Braitenberg vehicle and the random
//! controller, in `a4` and in arenas it never learned in: `maze`, `table` and a suite of
//! generated arenas.

use std::fmt::Write as _;

use khepera_lab::compare::Pooled;
use khepera_lab::drive::frozen_act;
use khepera_lab::experiment::{ControllerKind, RunConfig, TrainConfig};
use khepera_lab::frozen_runs::{controller_runs, frozen_runs};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::recipe::Recipe;
use khepera_lab::report::TrainReport;
use khepera_lab::runs::train_many;
use khepera_lab::stats::MeanStd;
use khepera_sim::Arena;

use crate::progress;

/// The arenas of the forward learner's frozen runs: the paper's, then two the recipe never
/// learns in.
pub const ARENAS: [&str; 3] = ["a4", "maze", "table"];

/// Avoidance moves of each frozen run, from each start pose.
pub const MOVES: u32 = 300;

/// The generated arenas of the suite it never learned in: five of each style, seeds far from
/// the ones `--train-arenas` examples learn through.
pub const SUITE: &str = "gen:rooms:1001..1005,gen:pillars:1001..1005,gen:clutter:1001..1005,\
                         gen:corridors:1001..1005";

/// A frozen learner as a controller that counts the moves its reflex chose.
struct Counting<'a> {
    config: &'a RunConfig,
    learner: AnyLearner,
    reflex: std::rc::Rc<std::cell::Cell<u32>>,
}

impl qlearn::Controller for Counting<'_> {
    fn decide(&mut self, situation: &qlearn::Situation) -> qlearn::WheelCommand {
        let mut n = 0;
        let command = frozen_act(self.config, &mut self.learner, situation, &mut n);
        self.reflex.set(self.reflex.get() + n);
        command
    }
}

/// `learner`'s frozen runs of `seed` in `arena`, and the share of its moves the reflex chose.
fn learner_runs(
    config: &RunConfig,
    arena: &Arena,
    seed: u64,
    learner: &AnyLearner,
) -> anyhow::Result<(Pooled, f64)> {
    let reflex = std::rc::Rc::new(std::cell::Cell::new(0u32));
    let pooled = frozen_runs(config, arena, seed, &[MOVES], &mut |_| {
        Box::new(Counting {
            config,
            learner: learner.clone(),
            reflex: reflex.clone(),
        }) as Box<dyn qlearn::Controller>
    })?[0];
    let share = f64::from(reflex.get()) / f64::from(pooled.avoidance_moves.max(1));
    Ok((pooled, share))
}

/// One controller's frozen runs in one arena, over the seeds.
struct Row {
    l_minus: MeanStd,
    l_plus: MeanStd,
    distance: MeanStd,
    /// The share of the moves the reflex chose (the learner's row only).
    reflex: Option<MeanStd>,
}

impl Row {
    fn of(pooled: &[Pooled]) -> Self {
        let mean = |f: fn(&Pooled) -> f32| MeanStd::of(pooled.iter().map(|p| f64::from(f(p))));
        Self {
            l_minus: mean(Pooled::l_minus),
            l_plus: mean(Pooled::l_plus),
            distance: mean(Pooled::distance_per_run_mm),
            reflex: None,
        }
    }
}

/// One arena's rows: the learner, the vehicle, the random controller.
struct ArenaRows {
    name: String,
    learner: Row,
    vehicle: Row,
    random: Row,
}

impl ArenaRows {
    /// Section 8's bound: L- within 0.02 of the vehicle's and at least half its distance.
    fn holds(&self) -> bool {
        self.learner.l_minus.mean <= self.vehicle.l_minus.mean + 0.02
            && self.learner.distance.mean >= 0.5 * self.vehicle.distance.mean
    }
}

/// The few lines on the literal Q-KOHON (`report`, trained as the paper says).
pub fn literal_finding(report: &TrainReport, passed: usize) -> String {
    format!(
        "the literal Q-KOHON (section 6): {} learning moves, {} seeds, then {} avoidance moves \
         in {}, exploration off:\n\
         L- {:.3}, L+ {:.3}, distance {:.0} mm; the learned criterion passed by {passed} of {} \
         runs.\n\
         Most of its neurones never win an update, and a neurone's motor weights copy the last\n\
         action performed, punished or not (docs/REPRODUCTION.md, \"Q-KOHON: readings of \
         section 6.2\").",
        report.iterations,
        report.runs.len(),
        report.test_moves,
        report.test_arena,
        report.summary.l_minus.mean,
        report.summary.l_plus.mean,
        report.summary.distance_mm.mean,
        report.runs.len(),
    )
}

/// Trains `som` and `som-qvec` under the forward recipe on `seeds` for `iterations` moves
/// through the recipe's arenas, runs each frozen from every start pose of [`ARENAS`] beside the vehicle and
/// the random controller, and shows the one that holds section 8's bound in more arenas (ties:
/// the lower mean L- over the arenas).
pub fn forward_tables(base: &RunConfig, seeds: &[u64], iterations: u32) -> anyhow::Result<String> {
    use rayon::prelude::*;
    let recipe = Recipe::Forward.settings();
    let mut config = base.clone();
    recipe.apply(&mut config)?;
    recipe.apply_learning(&mut config)?;
    // The arenas each seed learned in: with fewer learning moves than an episode's, one.
    let learned: Vec<Vec<String>> = seeds
        .iter()
        .map(|&seed| khepera_lab::suite::episode_arenas(&config, seed, iterations))
        .collect();
    let arenas: Vec<Arena> = ARENAS
        .iter()
        .map(|n| crate::args::resolve_arena("arena", n))
        .collect::<anyhow::Result<_>>()?;
    let train = TrainConfig {
        iterations,
        test_moves: 0,
        ..TrainConfig::default()
    };
    let family = [LearnerKind::Som, LearnerKind::SomQvec];
    let bar = progress::bar(
        u64::from(iterations) * (seeds.len() * family.len()) as u64,
        "training under --recipe forward",
    );
    let mut tables = Vec::new();
    for kind in family {
        let trained = train_many(&config, kind, seeds, &train, &|| bar.inc(1))?;
        let rows = arenas
            .iter()
            .map(|arena| {
                let runs = |f: &(dyn Fn(u64, usize) -> anyhow::Result<Pooled> + Sync)| {
                    (0..seeds.len())
                        .into_par_iter()
                        .map(|k| f(seeds[k], k))
                        .collect::<anyhow::Result<Vec<_>>>()
                };
                let learner = (0..seeds.len())
                    .into_par_iter()
                    .map(|k| learner_runs(&config, arena, seeds[k], &trained[k].0))
                    .collect::<anyhow::Result<Vec<_>>>()?;
                let mut row = Row::of(&learner.iter().map(|l| l.0).collect::<Vec<_>>());
                row.reflex = Some(MeanStd::of(learner.iter().map(|l| l.1)));
                let fixed = |kind: ControllerKind| {
                    runs(&|seed, _| Ok(controller_runs(&config, arena, seed, &[MOVES], kind)?[0]))
                };
                Ok(ArenaRows {
                    name: arena.name.clone(),
                    learner: row,
                    vehicle: Row::of(&fixed(ControllerKind::Braitenberg)?),
                    random: Row::of(&fixed(ControllerKind::Random)?),
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        tables.push((kind, rows, trained));
    }
    bar.finish_and_clear();
    let score = |rows: &[ArenaRows]| {
        let held = rows.iter().filter(|r| r.holds()).count();
        let l_minus: f64 = rows.iter().map(|r| r.learner.l_minus.mean).sum();
        (held, l_minus)
    };
    let best = if score(&tables[1].1).0 > score(&tables[0].1).0
        || (score(&tables[1].1).0 == score(&tables[0].1).0
            && score(&tables[1].1).1 <= score(&tables[0].1).1)
    {
        1
    } else {
        0
    };
    let (kind, rows, trained) = &tables[best];
    let (other, other_rows, _) = &tables[1 - best];
    let mut out = String::new();
    let episodes = learned.iter().map(Vec::len).max().unwrap_or(0);
    let mut drawn: Vec<&str> = learned.iter().flatten().map(String::as_str).collect();
    drawn.sort_unstable();
    drawn.dedup();
    let _ = writeln!(
        out,
        "\n{} under --recipe forward ({}):\n\
         {iterations} learning moves through the recipe's {} arenas in episodes of {} moves: \
         {episodes} episode{} per seed,\nin an arena drawn from the seed ({} seeds: {}).\n\
         Then, frozen, {MOVES} avoidance moves from each start pose, beside the Braitenberg \
         vehicle and the\nrandom controller in the same sessions (mean ± std over seeds; L- \
         and L+ per avoidance move,\nnet forward distance per run; reflex: the share of its \
         avoidance moves the Braitenberg reflex chose):\n",
        kind.name(),
        recipe.summary(),
        config.train_arenas.len(),
        config.episode_moves,
        if episodes == 1 { "" } else { "s" },
        seeds.len(),
        drawn.join(", "),
    );
    let _ = writeln!(
        out,
        "{:<8} {:<12} {:>15} {:>15} {:>17} {:>15}",
        "arena", "controller", "L-", "L+", "distance (mm)", "reflex"
    );
    for r in rows {
        let learned = match drawn.contains(&r.name.as_str()) {
            true => "",
            false => " (never learned in)",
        };
        for (k, (name, row)) in [
            (kind.name(), &r.learner),
            ("braitenberg", &r.vehicle),
            ("random", &r.random),
        ]
        .into_iter()
        .enumerate()
        {
            let arena = if k == 0 { r.name.as_str() } else { "" };
            let _ = writeln!(
                out,
                "{arena:<8} {name:<12} {:>15} {:>15} {:>17} {:>15}{}",
                format!("{:.3}", row.l_minus),
                format!("{:.3}", row.l_plus),
                format!("{:.0}", row.distance),
                row.reflex.map_or("-".to_owned(), |r| format!("{r:.2}")),
                if k == 0 { learned } else { "" },
            );
        }
    }
    let held: Vec<&str> = rows
        .iter()
        .filter(|r| r.holds())
        .map(|r| r.name.as_str())
        .collect();
    let _ = writeln!(
        out,
        "\n{}: L- within 0.02 of the vehicle's and at least half its distance in {} of {} \
         arenas{};\n{} in {} of {}.",
        kind.name(),
        held.len(),
        rows.len(),
        match held.is_empty() {
            true => String::new(),
            false => format!(" ({})", held.join(", ")),
        },
        other.name(),
        other_rows.iter().filter(|r| r.holds()).count(),
        other_rows.len(),
    );
    out += &suite_lines(&config, seeds, trained)?;
    let _ = write!(
        out,
        "`khepera train --learner {} --recipe forward` trains it alone; docs/REPRODUCTION.md\n\
         (\"Forward avoidance that holds\") measures every learner on 30 seeds.",
        kind.name()
    );
    Ok(out)
}

/// The suite of generated arenas: where the bound holds, the median and worst arena.
fn suite_lines(
    config: &RunConfig,
    seeds: &[u64],
    trained: &[(AnyLearner, khepera_lab::experiment::TrainResult)],
) -> anyhow::Result<String> {
    let suite: Vec<Arena> = khepera_sim::arena_list::expand(SUITE)?
        .iter()
        .map(|n| crate::args::resolve_arena("arena", n))
        .collect::<anyhow::Result<_>>()?;
    let learners: Vec<(u64, &AnyLearner)> = seeds
        .iter()
        .copied()
        .zip(trained.iter().map(|t| &t.0))
        .collect();
    let report = khepera_lab::suite::test_suite(
        config,
        &learners,
        &suite,
        MOVES,
        khepera_lab::frozen_runs::MAX_STEPS_PER_MOVE,
    )?;
    let mut reflex: Vec<f64> = report
        .arenas
        .iter()
        .filter_map(|a| a.reflex_share)
        .collect();
    reflex.sort_by(f64::total_cmp);
    let travel = |t: Option<f64>| t.map_or("-".to_owned(), |t| format!("{t:.2}"));
    Ok(format!(
        "\nin {} generated arenas it never learned in ({}), {MOVES} moves from each start pose:\n\
         the bound holds in {} of {} ({:.0} %); L- median {:.3}, worst {:.3} ({}); distance over \
         the vehicle's\nmedian {}, worst {}{}; reflex share median {}.\n\n",
        report.arenas.len(),
        SUITE,
        report.holding,
        report.arenas.len(),
        100.0 * report.share_holding,
        report.median_l_minus,
        report.worst_l_minus.0,
        report.worst_l_minus.1,
        travel(report.median_travel),
        travel(report.worst_travel.as_ref().map(|w| w.0)),
        report
            .worst_travel
            .as_ref()
            .map_or(String::new(), |w| format!(" ({})", w.1)),
        reflex
            .get(reflex.len() / 2)
            .map_or("-".to_owned(), |r| format!("{r:.2}")),
    ))
}
