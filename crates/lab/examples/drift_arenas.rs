//! Learning through many arenas under the forward recipe (docs/REPRODUCTION.md, "Learning
//! through many arenas"): every learner learns to 10x its paper budget B in one session, in
//! `a4` alone or through a list of generated arenas (the arena changes between episodes, as
//! `khepera train --train-arenas` does); its copies at B and at 10 B are tested frozen in
//! `a4`, `maze`, `table` and 20 generated arenas it never learned in, in the criterion's test
//! (50 avoidance moves from each start pose) and in 300-move runs from each start pose, with
//! and without the reflex, beside the Braitenberg vehicle in the same sessions.
//!
//! ```sh
//! cargo run --release -p khepera-lab --example drift_arenas -- --seeds 30 --candidates a4,mix
//! ```
//!
//! Options: `--seeds N` (1..=N, default 30), `--candidates a,b,...` (`a4`, `clutter`, `mix`,
//! `mix-long`; default all), `--learners a,b,...` (default all nine), `--generated-10b off`
//! (skip the generated arenas' tests at 10 B, to save time). Deterministic: the same options
//! print the same tables, whatever the number of threads.

use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::LearnerKind;
use khepera_lab::recipe::{FORWARD_ARENAS, FORWARD_EPISODE_MOVES, Recipe};
use khepera_lab::suite::{BOUND_EXTRA_L_MINUS, BOUND_MIN_TRAVEL, Episodes};
use khepera_sim::{Arena, arena_list};
use rayon::prelude::*;

mod drift_support;

use drift_support::{
    Cell, Tests, arg, candidates, cell, first_pass_cell, jobs, learn_to_10b, learners, mean,
    runs_of, seeds, test_copy, vehicle,
};

const FIXED: [&str; 3] = ["a4", "maze", "table"];
const GENERATED: &str = "gen:rooms:1001..1005,gen:pillars:1001..1005,gen:clutter:1001..1005,\
                         gen:corridors:1001..1005";
/// Generated arenas (of 20) where the bound must hold.
const GENERATED_NEEDED: usize = 18;

/// A candidate: where the forward recipe's learning takes place.
struct Candidate {
    name: &'static str,
    train: Vec<Arena>,
    episode_moves: u32,
}

fn arenas(list: &str) -> Vec<Arena> {
    arena_list::expand(list)
        .expect("an arena list")
        .iter()
        .map(|n| Arena::resolve(n).expect("an arena"))
        .collect()
}

impl Candidate {
    fn parse(name: &str) -> Self {
        let (name, list, episode_moves) = match name {
            "a4" => ("a4", "", 50),
            "clutter" => ("clutter", "a4,gen:clutter:1..50", 50),
            "mix" => ("mix", FORWARD_ARENAS, 50),
            "mix-long" => ("mix-long", FORWARD_ARENAS, FORWARD_EPISODE_MOVES),
            other => panic!("unknown candidate `{other}`"),
        };
        Self {
            name,
            train: if list.is_empty() {
                Vec::new()
            } else {
                arenas(list)
            },
            episode_moves,
        }
    }

    fn config(&self, a4: &Arena, seed: u64) -> RunConfig {
        let mut config = RunConfig::new(a4.clone(), seed);
        Recipe::Forward
            .settings()
            .apply(&mut config)
            .expect("the recipe");
        config.train_arenas = self.train.clone();
        config.episode_moves = self.episode_moves;
        config
    }
}

/// One learner-seed run of a candidate: per budget (B, 10 B), per test arena, with the reflex
/// and without.
struct Outcome {
    first_pass: Option<(u32, f32)>,
    tests: [Vec<Tests>; 2],
    off: [Vec<Tests>; 2],
}

fn learn(
    candidate: &Candidate,
    tested: &[&Arena],
    generated_10b: bool,
    kind: LearnerKind,
    seed: u64,
) -> Outcome {
    let config = candidate.config(tested[0], seed);
    let mut episodes = Episodes::new(&config);
    let session = match episodes.next(&config).expect("an episode") {
        Some(first) => first.session(&config),
        None => config.session(),
    }
    .expect("the learning session");
    let learned = learn_to_10b(
        &config,
        kind,
        seed,
        session,
        |session, moves| {
            if episodes.due(moves)
                && let Some(next) = episodes.next(&config).expect("an episode")
            {
                next.relocate(&config, session).expect("an episode's start");
            }
        },
        |k, learner| {
            let arenas = if k == 1 && !generated_10b {
                &tested[..FIXED.len()]
            } else {
                tested
            };
            (
                test_copy(&config, arenas, seed, learner),
                test_copy(&config, arenas, seed, learner.without_reflexes()),
            )
        },
    );
    Outcome {
        first_pass: learned.first_pass,
        tests: learned.tests,
        off: learned.off,
    }
}

/// One learner's figures under one candidate, with or without the reflex.
struct Figures {
    /// The 12 cells of `a4`, `maze`, `table`: (budget, arena, long) -> (cell, share, ok).
    fixed: Vec<(Cell, f64, bool)>,
    /// Per (budget, long): generated arenas meeting the bound, and how many were tested.
    generated: Vec<(usize, usize)>,
    /// Per (budget, long): median and worst L- excess over the vehicle's over the generated.
    generated_l: Vec<(f64, f64)>,
    excess: f64,
    holds: bool,
}

fn figures(of: &[&Outcome], vehicles: &[Vec<Tests>], off: bool) -> Figures {
    let mut fixed = Vec::new();
    let mut generated = Vec::new();
    let mut generated_l = Vec::new();
    let mut excess = 0.0;
    let mut holds = true;
    for b in 0..2 {
        for long in [false, true] {
            let tested = if off { &of[0].off[b] } else { &of[0].tests[b] }.len();
            let mut count = 0;
            let mut gl = Vec::new();
            for a in 0..tested {
                let m = cell(
                    &of.iter()
                        .map(|o| if off { &o.off[b][a] } else { &o.tests[b][a] })
                        .collect::<Vec<_>>(),
                    long,
                );
                let r = cell(&vehicles.iter().map(|v| &v[a]).collect::<Vec<_>>(), long);
                let bound = r.l_minus + BOUND_EXTRA_L_MINUS;
                let share = m.distance / r.distance;
                let ok = m.l_minus <= bound && share >= BOUND_MIN_TRAVEL;
                excess += (m.l_minus - bound).max(0.0);
                if a < FIXED.len() {
                    holds &= ok;
                    fixed.push((m, share, ok));
                } else {
                    count += usize::from(ok);
                    gl.push(m.l_minus - r.l_minus);
                }
            }
            let n = tested - FIXED.len();
            if n > 0 {
                holds &= count >= GENERATED_NEEDED;
                gl.sort_by(f64::total_cmp);
                generated_l.push((gl[n / 2], gl[n - 1]));
            } else {
                generated_l.push((f64::NAN, f64::NAN));
            }
            generated.push((count, n));
        }
    }
    // Reorder the fixed cells as (budget, arena, test).
    let mut ordered = Vec::new();
    for b in 0..2 {
        for a in 0..FIXED.len() {
            for l in 0..2 {
                ordered.push(fixed[b * 2 * FIXED.len() + l * FIXED.len() + a]);
            }
        }
    }
    Figures {
        fixed: ordered,
        generated,
        generated_l,
        excess,
        holds,
    }
}

fn main() {
    let seeds = seeds();
    let candidates = candidates("a4,clutter,mix,mix-long", Candidate::parse);
    let learners = learners();
    let generated_10b = arg("--generated-10b").as_deref() != Some("off");
    let mut test_arenas = arenas(&FIXED.join(","));
    test_arenas.extend(arenas(GENERATED));
    let tested: Vec<&Arena> = test_arenas.iter().collect();
    let started = std::time::Instant::now();
    let vehicles: Vec<Vec<Tests>> = seeds.par_iter().map(|&s| vehicle(&tested, s)).collect();
    println!(
        "drift_arenas: {} seeds (1..={}), the forward recipe; tests at B and 10 B in {} and \
         {GENERATED}{}",
        seeds.len(),
        seeds.len(),
        FIXED.join(", "),
        if generated_10b {
            ""
        } else {
            " (the generated arenas at B only)"
        }
    );
    println!("\nthe Braitenberg vehicle (mean L- / mean distance per run, mm):\n");
    println!(
        "| test | {} | generated (median L-, median distance) |",
        FIXED.join(" | ")
    );
    println!("|---|{}---|", "---|".repeat(FIXED.len()));
    for (long, name) in [(false, "criterion (50 moves)"), (true, "300-move runs")] {
        let cells: Vec<Cell> = (0..tested.len())
            .map(|a| cell(&vehicles.iter().map(|v| &v[a]).collect::<Vec<_>>(), long))
            .collect();
        let mut l: Vec<f64> = cells[FIXED.len()..].iter().map(|c| c.l_minus).collect();
        let mut d: Vec<f64> = cells[FIXED.len()..].iter().map(|c| c.distance).collect();
        l.sort_by(f64::total_cmp);
        d.sort_by(f64::total_cmp);
        println!(
            "| {name} | {} | {:.3} / {:.0} |",
            cells[..FIXED.len()]
                .iter()
                .map(|c| format!("{:.3} / {:.0}", c.l_minus, c.distance))
                .collect::<Vec<_>>()
                .join(" | "),
            l[l.len() / 2],
            d[d.len() / 2]
        );
    }
    let jobs = jobs(candidates.len(), &learners, &seeds);
    let outcomes: Vec<Outcome> = jobs
        .par_iter()
        .map(|&(c, k, s)| learn(&candidates[c], &tested, generated_10b, k, s))
        .collect();
    let mut header = String::from("| learner | holds | first pass (moves, L-) ");
    for b in ["B", "10B"] {
        for a in FIXED {
            for t in ["c", "r"] {
                header += &format!("| {b} {a} {t} ");
            }
        }
    }
    for b in ["B", "10B"] {
        for t in ["c", "r"] {
            header += &format!("| {b} gen {t} ");
        }
    }
    let rule = "|---|".to_owned() + &"---|".repeat(2 + 12 + 4);
    let mut summary = Vec::new();
    for (c, candidate) in candidates.iter().enumerate() {
        let mut holding = Vec::new();
        let mut holding_off = Vec::new();
        let mut steady = Vec::new();
        let mut excess = 0.0;
        for off in [false, true] {
            println!(
                "\n**`{}`**{}: each cell mean L- / share of the vehicle's distance, `*` where \
                 it misses the bound (L- <= the vehicle's + {BOUND_EXTRA_L_MINUS}, share >= \
                 {BOUND_MIN_TRAVEL}); c: the \
                 criterion's test, r: 300-move runs; gen: generated arenas meeting the bound \
                 (median / worst L- over the vehicle's).\n",
                candidate.name,
                if off {
                    " with the reflex left out at test time"
                } else {
                    ""
                }
            );
            println!("{header}|\n{rule}");
            for &kind in &learners {
                let of = runs_of(&jobs, &outcomes, c, kind);
                let f = figures(&of, &vehicles, off);
                let passed: Vec<(u32, f32)> = of.iter().filter_map(|o| o.first_pass).collect();
                let first_l = mean(passed.iter().map(|p| p.1));
                let first = first_pass_cell(&passed, of.len());
                if off {
                    if f.holds {
                        holding_off.push(kind.name());
                    }
                } else {
                    excess += f.excess;
                    if f.holds {
                        holding.push(kind.name());
                        // 10 B, a4, criterion test: the 7th fixed cell.
                        if f.fixed[6].0.l_minus <= first_l + 0.01 {
                            steady.push(kind.name());
                        }
                    }
                }
                let mut cells = String::new();
                for (m, share, ok) in &f.fixed {
                    cells += &format!(
                        "| {:.3} / {:.2}{} ",
                        m.l_minus,
                        share,
                        if *ok { "" } else { " *" }
                    );
                }
                for ((count, n), (median, worst)) in f.generated.iter().zip(&f.generated_l) {
                    cells += &if *n == 0 {
                        "| - ".to_owned()
                    } else {
                        format!("| {count}/{n} ({median:+.3} / {worst:+.3}) ")
                    };
                }
                println!(
                    "| {} | {} | {first} {cells}|",
                    kind.name(),
                    if f.holds { "yes" } else { "no" }
                );
            }
        }
        let names = |v: &[&str]| {
            if v.is_empty() {
                "none".to_owned()
            } else {
                v.join(", ")
            }
        };
        let line = format!(
            "{}: score {} ({}); with the reflex off {} ({}); of those holding, L- at 10 B <= \
             first pass + 0.01: {} ({}); collision excess {:.3}",
            candidate.name,
            holding.len(),
            names(&holding),
            holding_off.len(),
            names(&holding_off),
            steady.len(),
            names(&steady),
            excess
        );
        println!("\n{line}");
        summary.push(line);
    }
    println!("\nsummary:");
    for line in summary {
        println!("- {line}");
    }
    eprintln!("wall time {:.0} s", started.elapsed().as_secs_f64());
}
