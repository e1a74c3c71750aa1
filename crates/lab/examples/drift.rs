//! The drift of long learning under section 8's three remedies, and the candidate fixes
//! (docs/REPRODUCTION.md, "Forward avoidance that holds"): every learner learns in `a4` to 10x
//! its paper budget B in one session; its copies at B and at 10 B are tested frozen in `a4`,
//! `maze` and `table`, in the criterion's test (50 avoidance moves from each start pose) and in
//! 300-move runs from each start pose (the same sessions), beside the Braitenberg vehicle.
//!
//! ```sh
//! cargo run --release -p khepera-lab --example drift -- --seeds 30 --candidates baseline,replay
//! ```
//!
//! Options: `--seeds N` (1..=N, default 30), `--candidates a,b,...` (`baseline`, `replay`,
//! `floor`, `anneal`, `veto`, `escape`, or fixes joined by `+`, e.g. `veto+escape`; default all
//! single ones), `--learners a,b,...` (default all nine), `--reflex-off` (also test each copy
//! without its reflex). Deterministic: the same options print the same tables, whatever the
//! number of threads.

use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::LearnerKind;
use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::{Forbid, Remedies};
use khepera_sim::Arena;
use qlearn::{RewardRule, Steady};
use rayon::prelude::*;

mod drift_support;

use drift_support::{
    Tests, candidates, cell, first_pass_cell, jobs, learn_to_10b, learners, runs_of, seeds,
    test_copy, vehicle,
};

const ARENAS: [&str; 3] = ["a4", "maze", "table"];

/// A candidate: its name, the drift fixes and the reward rule.
#[derive(Clone)]
struct Candidate {
    name: String,
    fixes: Vec<String>,
}

impl Candidate {
    fn parse(name: &str) -> Self {
        let fixes = match name {
            "baseline" => Vec::new(),
            n => n.split('+').map(str::to_owned).collect(),
        };
        for f in &fixes {
            assert!(
                ["replay", "floor", "anneal", "veto", "escape"].contains(&f.as_str()),
                "unknown fix `{f}`"
            );
        }
        Self {
            name: name.to_owned(),
            fixes,
        }
    }

    fn has(&self, fix: &str) -> bool {
        self.fixes.iter().any(|f| f == fix)
    }

    /// The learning run's configuration for `kind` and `seed`.
    fn config(&self, a4: &Arena, kind: LearnerKind, seed: u64) -> RunConfig {
        let mut config = RunConfig::new(a4.clone(), seed);
        let remedies = Remedies {
            forbid: Forbid::Shuttle,
            reward: if self.has("escape") {
                RewardRule::ForwardEscape
            } else {
                RewardRule::Forward
            },
            reflexes: Reflex::Braitenberg,
        };
        remedies.apply(&mut config).expect("the remedies");
        config.steady = Steady {
            replay: self.has("replay"),
            floor: self.has("floor"),
            anneal: if self.has("anneal") {
                kind.paper_budget()
            } else {
                0
            },
            veto: self.has("veto"),
        };
        config
    }
}

/// One learner-seed run of a candidate.
struct Outcome {
    /// L- of the first passing criterion test in `a4`, and its learning moves.
    first_pass: Option<(u32, f32)>,
    /// Per budget (B, 10 B), per arena.
    tests: [Vec<Tests>; 2],
    /// The same without the reflex, if asked.
    reflex_off: Option<[Vec<Tests>; 2]>,
}

fn learn(
    candidate: &Candidate,
    arenas: &[&Arena],
    kind: LearnerKind,
    seed: u64,
    reflex_off: bool,
) -> Outcome {
    let config = candidate.config(arenas[0], kind, seed);
    let learned = learn_to_10b(
        &config,
        kind,
        seed,
        config.session().expect("the learning session"),
        |_, _| {},
        |_, learner| {
            let tests = test_copy(&config, arenas, seed, learner);
            let off = if reflex_off {
                test_copy(&config, arenas, seed, learner.without_reflexes())
            } else {
                Vec::new()
            };
            (tests, off)
        },
    );
    Outcome {
        first_pass: learned.first_pass,
        tests: learned.tests,
        reflex_off: reflex_off.then_some(learned.off),
    }
}

fn main() {
    let seeds = seeds();
    let candidates = candidates("baseline,replay,floor,anneal,veto,escape", Candidate::parse);
    let learners = learners();
    let reflex_off = std::env::args().any(|a| a == "--reflex-off");
    let arenas: Vec<Arena> = ARENAS
        .iter()
        .map(|n| Arena::resolve(n).expect("a built-in arena"))
        .collect();
    let arenas: Vec<&Arena> = arenas.iter().collect();
    let started = std::time::Instant::now();
    let vehicles: Vec<Vec<Tests>> = seeds.par_iter().map(|&s| vehicle(&arenas, s)).collect();
    let reference =
        |a: usize, long: bool| cell(&vehicles.iter().map(|v| &v[a]).collect::<Vec<_>>(), long);
    println!(
        "drift: {} seeds (1..={}), learning in a4 with forbid shuttle, reward forward, reflexes \
         braitenberg; tests at B and 10 B in {}",
        seeds.len(),
        seeds.len(),
        ARENAS.join(", ")
    );
    println!("\nthe Braitenberg vehicle (mean L- / mean distance per run, mm):\n");
    println!("| test | {} |", ARENAS.join(" | "));
    println!("|---|{}", "---|".repeat(ARENAS.len()));
    for (long, name) in [(false, "criterion (50 moves)"), (true, "300-move runs")] {
        let cells: Vec<String> = (0..ARENAS.len())
            .map(|a| {
                let c = reference(a, long);
                format!("{:.3} / {:.0}", c.l_minus, c.distance)
            })
            .collect();
        println!("| {name} | {} |", cells.join(" | "));
    }
    let jobs = jobs(candidates.len(), &learners, &seeds);
    let outcomes: Vec<Outcome> = jobs
        .par_iter()
        .map(|&(c, k, s)| learn(&candidates[c], &arenas, k, s, reflex_off))
        .collect();
    let conditions: Vec<(usize, usize, bool)> = (0..2)
        .flat_map(|b| (0..ARENAS.len()).flat_map(move |a| [(b, a, false), (b, a, true)]))
        .collect();
    for (c, candidate) in candidates.iter().enumerate() {
        let mut holding = Vec::new();
        let mut excess = 0.0;
        println!(
            "\n**{}**: each cell mean L- / share of the vehicle's distance; `*` misses the bound \
             (L- <= the vehicle's + 0.02, share >= 0.5). c: the criterion's test, r: 300-move runs.\n",
            candidate.name
        );
        let mut header = String::from("| learner | holds | first pass (moves, L-) ");
        for (b, a, long) in &conditions {
            header += &format!(
                "| {} {} {} ",
                ["B", "10B"][*b],
                ARENAS[*a],
                if *long { "r" } else { "c" }
            );
        }
        println!("{header}|");
        println!("|---|---|---|{}", "---|".repeat(conditions.len()));
        for &kind in &learners {
            let of = runs_of(&jobs, &outcomes, c, kind);
            let mut holds = true;
            let mut cells = String::new();
            for &(b, a, long) in &conditions {
                let m = cell(&of.iter().map(|o| &o.tests[b][a]).collect::<Vec<_>>(), long);
                let r = reference(a, long);
                let bound = r.l_minus + 0.02;
                let share = m.distance / r.distance;
                let ok = m.l_minus <= bound && share >= 0.5;
                holds &= ok;
                excess += (m.l_minus - bound).max(0.0);
                cells += &format!(
                    "| {:.3} / {:.2}{} ",
                    m.l_minus,
                    share,
                    if ok { "" } else { " *" }
                );
            }
            let passed: Vec<(u32, f32)> = of.iter().filter_map(|o| o.first_pass).collect();
            let first = first_pass_cell(&passed, of.len());
            if holds {
                holding.push(kind.name());
            }
            println!(
                "| {} | {} | {first} {cells}|",
                kind.name(),
                if holds { "yes" } else { "no" }
            );
        }
        println!(
            "\n{}: score {} ({}), collision excess {:.3}",
            candidate.name,
            holding.len(),
            if holding.is_empty() {
                "none".to_owned()
            } else {
                holding.join(", ")
            },
            excess
        );
        if reflex_off {
            println!(
                "\n{} with the reflex left out at test time (mean L- / share):\n",
                candidate.name
            );
            println!(
                "| learner | {} |",
                conditions
                    .iter()
                    .map(|(b, a, l)| format!(
                        "{} {} {}",
                        ["B", "10B"][*b],
                        ARENAS[*a],
                        if *l { "r" } else { "c" }
                    ))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
            println!("|---|{}", "---|".repeat(conditions.len()));
            for &kind in &learners {
                let of = runs_of(&jobs, &outcomes, c, kind);
                let mut holds = true;
                let cells: Vec<String> = conditions
                    .iter()
                    .map(|&(b, a, long)| {
                        let off: Vec<&Tests> = of
                            .iter()
                            .map(|o| &o.reflex_off.as_ref().expect("reflex-off tests")[b][a])
                            .collect();
                        let m = cell(&off, long);
                        let r = reference(a, long);
                        let ok = m.l_minus <= r.l_minus + 0.02 && m.distance / r.distance >= 0.5;
                        holds &= ok;
                        format!(
                            "{:.3} / {:.2}{}",
                            m.l_minus,
                            m.distance / r.distance,
                            if ok { "" } else { " *" }
                        )
                    })
                    .collect();
                println!(
                    "| {} ({}) | {} |",
                    kind.name(),
                    if holds { "holds" } else { "no" },
                    cells.join(" | ")
                );
            }
        }
    }
    eprintln!("wall time {:.0} s", started.elapsed().as_secs_f64());
}
