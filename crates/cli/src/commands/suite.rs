//! Learning through many arenas, testing over a suite and who avoided, on `train` and
//! `compare`: the flags resolved, the suite run, and their text.

use khepera_lab::compare::{Comparison, Subject};
use khepera_lab::experiment::{EPISODE_MOVES, RunConfig, TrainConfig, TrainResult};
use khepera_lab::learners::AnyLearner;
use khepera_lab::recipe::Learning;
use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::Remedies;
use khepera_lab::report::TrainReport;
use khepera_lab::suite::{self, LearnerSuite, SuiteReport};
use khepera_sim::Arena;
use khepera_sim::arena_list;

use crate::args::suite::{SuiteArgs, SuiteTestArgs, TestReflex};

/// `--test-suite`, `--suite-moves` and `--test-reflex`, resolved.
pub struct SuiteTest {
    /// The suite's arenas (empty without `--test-suite`).
    suite: Vec<Arena>,
    /// `--suite-moves`, if given.
    moves: Option<u32>,
    test_reflex: bool,
}

/// `train`'s flags of this kind, resolved.
pub struct SuiteSettings {
    /// `--train-arenas` as written, and its arenas (empty without it).
    train_list: Option<String>,
    train_arenas: Vec<Arena>,
    episode_moves: u32,
    /// The tests.
    pub test: SuiteTest,
}

/// The names and arenas of the list `text` given to `flag`.
fn list(flag: &str, text: &str) -> anyhow::Result<(Vec<String>, Vec<Arena>)> {
    use anyhow::Context;
    let names = arena_list::expand(text).with_context(|| format!("cannot use {flag}"))?;
    let arenas = names
        .iter()
        .map(|name| crate::args::resolve_arena(flag, name))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok((names, arenas))
}

impl SuiteTest {
    /// Resolves the flags: loads the suite, refuses one that shares an arena with `learning`
    /// (the learning's arenas as written) and `--test-reflex off` without a reflex.
    pub fn resolve(
        args: &SuiteTestArgs,
        learning: &[String],
        remedies: &Remedies,
    ) -> anyhow::Result<Self> {
        let suite = match &args.test_suite {
            Some(text) => {
                let (names, arenas) = list("--test-suite", text)?;
                suite::check_disjoint(learning, &names)?;
                arenas
            }
            None => Vec::new(),
        };
        if args.test_reflex == TestReflex::Off && remedies.reflexes == Reflex::None {
            anyhow::bail!(
                "--test-reflex off tests a learner without its reflex: use it with \
                 --reflexes braitenberg"
            );
        }
        Ok(Self {
            suite,
            moves: args.suite_moves,
            test_reflex: args.test_reflex == TestReflex::On,
        })
    }

    /// Whether the tests are of the learners alone.
    pub fn learner_alone(&self) -> bool {
        !self.test_reflex
    }

    /// Sets the tests' reflex of `config`.
    pub fn apply(&self, config: &mut RunConfig) {
        config.test_reflex = self.test_reflex;
    }

    /// The suite's tests of `learners` (seed, learner), `default_moves` avoidance moves per
    /// run unless `--suite-moves` says otherwise; `None` without a suite.
    pub fn run(
        &self,
        config: &RunConfig,
        learners: &[(u64, &AnyLearner)],
        default_moves: u32,
        max_steps_per_move: u32,
    ) -> anyhow::Result<Option<SuiteReport>> {
        if self.suite.is_empty() {
            return Ok(None);
        }
        Ok(Some(suite::test_suite(
            config,
            learners,
            &self.suite,
            self.moves.unwrap_or(default_moves),
            max_steps_per_move,
        )?))
    }

    /// Every learner's suite in `comparison` (whose cells kept their learners), in row order.
    pub fn of_comparison(
        &self,
        config: &RunConfig,
        comparison: &Comparison,
    ) -> anyhow::Result<Option<Vec<LearnerSuite>>> {
        if self.suite.is_empty() {
            return Ok(None);
        }
        let mut suites = Vec::new();
        for row in &comparison.rows {
            let Subject::Learner(kind) = row.subject else {
                continue;
            };
            let learners: Vec<(u64, &AnyLearner)> = comparison
                .cells
                .iter()
                .filter(|c| c.subject == row.subject)
                .filter_map(|c| c.learner.as_ref().map(|l| (c.seed, l)))
                .collect();
            let moves = self.moves.unwrap_or(COMPARE_SUITE_MOVES);
            if let Some(suite) = self.run(
                config,
                &learners,
                moves,
                comparison.config.max_steps_per_move,
            )? {
                suites.push(LearnerSuite {
                    learner: kind,
                    suite,
                });
            }
        }
        Ok(Some(suites))
    }
}

/// Avoidance moves of `compare`'s suite runs by default: `train`'s test length.
const COMPARE_SUITE_MOVES: u32 = 300;

impl SuiteSettings {
    /// Resolves `train`'s flags (`arena` is `--arena`, the learning's arena without
    /// `--train-arenas` and without `recipe`'s learning arenas, which `--train-arenas` and
    /// `--episode-moves` replace); refuses a recording of several arenas given by
    /// `--train-arenas`, and a recording leaves the recipe's arenas out.
    pub fn resolve(
        args: &SuiteArgs,
        arena: &str,
        remedies: &Remedies,
        recipe: Option<Learning>,
        recorded: bool,
    ) -> anyhow::Result<Self> {
        let recipe = recipe.filter(|_| !recorded);
        let (train_list, train_names, train_arenas) = match (&args.train_arenas, recipe) {
            (Some(text), _) => {
                let (names, arenas) = list("--train-arenas", text)?;
                (Some(text.clone()), names, arenas)
            }
            (None, Some(learning)) => {
                let (names, arenas) = list("--recipe", learning.arenas)?;
                (Some(learning.arenas.to_owned()), names, arenas)
            }
            (None, None) => (None, vec![arena.to_owned()], Vec::new()),
        };
        let episode_moves = match (args.episode_moves, recipe) {
            (Some(moves), _) => moves,
            (None, Some(learning)) if args.train_arenas.is_none() => learning.episode_moves,
            (None, _) => EPISODE_MOVES,
        };
        if args.episode_moves.is_some() && train_arenas.is_empty() {
            anyhow::bail!(
                "--episode-moves cuts the learning through arenas into episodes: use it with \
                 --train-arenas or --recipe forward"
            );
        }
        let test = SuiteTest::resolve(&args.test, &train_names, remedies)?;
        if recorded && !(train_arenas.is_empty() && test.suite.is_empty()) {
            anyhow::bail!(
                "--mcap and --live show one arena: record a run of the saved model in one arena \
                 with `run --controller model --arena NAME --mcap`"
            );
        }
        Ok(Self {
            train_list,
            train_arenas,
            episode_moves,
            test,
        })
    }

    /// Sets the learning arenas and the tests' reflex of `config`.
    pub fn apply(&self, config: &mut RunConfig) {
        config.train_arenas = self.train_arenas.clone();
        config.episode_moves = self.episode_moves;
        self.test.apply(config);
    }

    /// `report` naming the learning arenas and saying whether the tests were of the learner
    /// alone.
    pub fn named(&self, mut report: TrainReport) -> TrainReport {
        if let Some(list) = &self.train_list {
            report.arena = list.clone();
            report.train_arenas = Some(self.train_arenas.iter().map(|a| a.name.clone()).collect());
        }
        report.learner_alone = self.test.learner_alone();
        report
    }

    /// `report` with what these flags add: the learning arenas, whether the tests were of the
    /// learner alone, and the suite's frozen tests of `results` (one learner per seed).
    pub fn judged(
        &self,
        mut report: TrainReport,
        config: &RunConfig,
        results: &[(AnyLearner, TrainResult)],
        train: &TrainConfig,
    ) -> anyhow::Result<TrainReport> {
        report = self.named(report);
        let learners: Vec<(u64, &AnyLearner)> = results
            .iter()
            .map(|(learner, r)| (r.test.seed, learner))
            .collect();
        report.suite = self.test.run(
            config,
            &learners,
            train.test_moves,
            train.max_steps_per_move,
        )?;
        Ok(report)
    }
}

/// What the flags add to `train`'s text: the reflex's share of the tests' moves, and the
/// suite's table; `None` when none was given.
pub fn text(report: &TrainReport) -> Option<String> {
    let mut lines = Vec::new();
    if let Some(share) = report.reflex_share {
        lines.push(format!(
            "the reflex chose {:.1} % of the test's avoidance moves (mean over runs, std {:.1})",
            100.0 * share.mean,
            100.0 * share.std
        ));
    }
    if report.learner_alone {
        lines.push("tested alone: the reflex was left out of every frozen test".to_owned());
    }
    if let Some(suite) = &report.suite {
        lines.push(suite_table(suite));
    }
    (!lines.is_empty()).then(|| format!("\n{}", lines.join("\n")))
}

/// What the flags add to `compare`'s text: each learner's reflex share in the criterion's
/// tests, and each learner's suite; `None` when none applies.
pub fn compare_text(
    comparison: &Comparison,
    learner_alone: bool,
    suites: Option<&[LearnerSuite]>,
) -> Option<String> {
    let mut lines = Vec::new();
    let shares: Vec<String> = comparison
        .rows
        .iter()
        .filter_map(|r| {
            r.after
                .reflex_share
                .map(|s| format!("{} {:.1} %", r.subject.name(), 100.0 * s.mean))
        })
        .collect();
    if !shares.is_empty() {
        lines.push(format!(
            "the reflex chose, of the avoidance moves of the tests after learning (mean over \
             seeds): {}",
            shares.join(", ")
        ));
    }
    if learner_alone {
        lines.push("tested alone: the reflex was left out of every frozen test".to_owned());
    }
    for s in suites.unwrap_or_default() {
        lines.push(format!("\n{}:{}", s.learner.name(), suite_table(&s.suite)));
    }
    (!lines.is_empty()).then(|| format!("\n{}", lines.join("\n")))
}

/// The suite's table: one arena a line, then the aggregate.
pub fn suite_table(s: &SuiteReport) -> String {
    let reflex = s.arenas.iter().any(|a| a.reflex_share.is_some());
    let mut text = format!(
        "\nfrozen tests over the suite: {} arenas, {} avoidance moves from each start pose, the \
         Braitenberg vehicle in the same sessions\n{:<26} {:>7} {:>7} {:>9} {:>7} {:>9} {:>7}{} {:>5}\n",
        s.arenas.len(),
        s.test_moves,
        "arena",
        "L+",
        "L-",
        "dist mm",
        "veh L-",
        "veh mm",
        "travel",
        if reflex {
            format!(" {:>7}", "reflex")
        } else {
            String::new()
        },
        "bound"
    );
    for a in &s.arenas {
        text += &format!(
            "{:<26} {:>7.3} {:>7.3} {:>9.0} {:>7.3} {:>9.0} {:>7}{} {:>5}\n",
            a.arena,
            a.l_plus,
            a.l_minus,
            a.distance_mm,
            a.vehicle_l_minus,
            a.vehicle_distance_mm,
            a.travel.map_or("-".to_owned(), |t| format!("{t:.2}x")),
            match (reflex, a.reflex_share) {
                (true, Some(r)) => format!(" {:>6.1}%", 100.0 * r),
                (true, None) => format!(" {:>7}", "-"),
                _ => String::new(),
            },
            if a.holds { "holds" } else { "fails" }
        );
    }
    text += &format!(
        "L-: median {:.3}, worst {:.3} ({}); travel: median {}, worst {}\n\
         the bound (L- <= the vehicle's + {}, distance >= {}x the vehicle's) holds in {} of {} \
         arenas ({:.0} %)",
        s.median_l_minus,
        s.worst_l_minus.0,
        s.worst_l_minus.1,
        s.median_travel
            .map_or("-".to_owned(), |t| format!("{t:.2}x")),
        s.worst_travel
            .as_ref()
            .map_or("-".to_owned(), |(t, name)| format!("{t:.2}x ({name})")),
        s.bound_extra_l_minus,
        s.bound_min_travel,
        s.holding,
        s.arenas.len(),
        100.0 * s.share_holding
    );
    text
}
