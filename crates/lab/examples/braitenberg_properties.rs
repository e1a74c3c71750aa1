//! The Braitenberg vehicle of figure 3 under each simulator property that could make it
//! collide or keep moving (docs/REPRODUCTION.md, "The Braitenberg vehicle: collisions and
//! rest"): the sensor and wheel noise, the rounding of its command, the arena.
//!
//! ```sh
//! cargo run --release -p khepera-lab --example braitenberg_properties -- 30
//! ```
//!
//! The argument is the number of seeds (1..=N, default 30). Each variant changes one thing
//! from the defaults. For every seed: a run of 1,000 control steps (L-, collisions, rest at the
//! end, the greatest front reading) and a run of 210 (figure 5: the share of the arena's 1 cm
//! cells the body covered). Deterministic: the same seeds print the same table.

use khepera_lab::experiment::RunConfig;
use khepera_lab::stats::MeanStd;
use khepera_sim::{Arena, Pose, SimConfig};
use qlearn::{Braitenberg, Controller, Rounding};
use rayon::prelude::*;

/// Control steps of the long run (figure 14's runs, `khepera run`'s default).
const LONG: u32 = 1_000;
/// Control steps of figure 5's trace.
const FIGURE_5: u32 = 210;
/// The last steps that must move less than [`REST_MM`] for a run to count as at rest.
const REST_STEPS: usize = 100;
/// Path length of the centre over the last [`REST_STEPS`] below which the robot is at rest, mm.
const REST_MM: f32 = 1.0;

struct Variant {
    label: &'static str,
    arena: &'static str,
    sim: SimConfig,
    rounding: Rounding,
}

fn variants() -> Vec<Variant> {
    let d = SimConfig::default();
    let with = |f: &dyn Fn(&mut SimConfig)| {
        let mut s = d.clone();
        f(&mut s);
        s
    };
    let v = |label, arena, sim, rounding| Variant {
        label,
        arena,
        sim,
        rounding,
    };
    // A change of the simulator in a4, rounding to nearest.
    let a4 = |label, f: &dyn Fn(&mut SimConfig)| v(label, "a4", with(f), Rounding::Nearest);
    vec![
        v("default", "a4", d.clone(), Rounding::Nearest),
        a4("wheel noise 0", &|s| s.drive.speed_noise = 0.0),
        a4("wheel noise 0.1", &|s| s.drive.speed_noise = 0.1),
        a4("no sensor noise", &|s| {
            s.sensor.gain_noise = 0.0;
            s.sensor.offset_noise = 0.0;
        }),
        a4("sensor gain noise 0.1 (Michel)", &|s| {
            s.sensor.gain_noise = 0.1
        }),
        a4("sensor offset noise 0.034 (Enki sd 20)", &|s| {
            s.sensor.offset_noise = 0.034
        }),
        a4("gain 0.1 + offset 0.034", &|s| {
            s.sensor.gain_noise = 0.1;
            s.sensor.offset_noise = 0.034;
        }),
        v(
            "rounding toward zero",
            "a4",
            d.clone(),
            Rounding::TowardZero,
        ),
        v("arena cluttered", "cluttered", d.clone(), Rounding::Nearest),
    ]
}

/// What one seed's runs show.
struct Outcome {
    l_minus: f32,
    collided: bool,
    at_rest: bool,
    max_front: f32,
    coverage: f32,
}

fn run(variant: &Variant, arena: &Arena, seed: u64, steps: u32) -> (f32, bool, f32, Vec<Pose>) {
    let mut config = RunConfig::new(arena.clone(), seed);
    config.sim = variant.sim.clone();
    let start = config.start_pose().expect("start pose");
    let mut session = config.session_in(arena, start, seed).expect("session");
    let mut vehicle = Braitenberg {
        rounding: variant.rounding,
        ..Braitenberg::default()
    };
    let mut poses = vec![start];
    let mut max_front = 0.0f32;
    for _ in 0..steps {
        let outcome = session.step(&mut |s| vehicle.decide(s));
        max_front = outcome.next[..6].iter().fold(max_front, |m, &v| m.max(v));
        poses.push(session.pose());
    }
    let i = session.indicators();
    (i.l_minus(), i.negative > 0, max_front, poses)
}

fn path_mm(poses: &[Pose]) -> f32 {
    poses
        .windows(2)
        .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
        .sum()
}

/// The share of the 1 cm cells of the arena's bounding box whose centre the body covered.
fn coverage(arena: &Arena, poses: &[Pose], radius: f32) -> f32 {
    let (lo, hi) = arena.bounds();
    let (nx, ny) = (
        ((hi[0] - lo[0]) / 10.0) as usize,
        ((hi[1] - lo[1]) / 10.0) as usize,
    );
    let mut covered = vec![false; nx * ny];
    for p in poses {
        for (k, c) in covered.iter_mut().enumerate() {
            let cx = lo[0] + (k % nx) as f32 * 10.0 + 5.0;
            let cy = lo[1] + (k / nx) as f32 * 10.0 + 5.0;
            if (cx - p.x).hypot(cy - p.y) <= radius {
                *c = true;
            }
        }
    }
    covered.iter().filter(|&&c| c).count() as f32 / covered.len() as f32
}

fn outcome(variant: &Variant, arena: &Arena, seed: u64) -> Outcome {
    let (l_minus, collided, max_front, poses) = run(variant, arena, seed, LONG);
    let at_rest = path_mm(&poses[poses.len() - REST_STEPS - 1..]) < REST_MM;
    let (_, _, _, short) = run(variant, arena, seed, FIGURE_5);
    Outcome {
        l_minus,
        collided,
        at_rest,
        max_front,
        coverage: coverage(arena, &short, variant.sim.body.radius_mm),
    }
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("the number of seeds"))
        .unwrap_or(30);
    println!(
        "| variant | arena | L- mean ± std ({LONG} steps) | runs with a collision | runs at rest at the end | greatest front reading, median | sheet covered in {FIGURE_5} steps, mean ± std |"
    );
    println!("|---|---|---|---|---|---|---|");
    for variant in variants() {
        let arena = Arena::resolve(variant.arena).expect("arena");
        let outcomes: Vec<Outcome> = (1..=seeds)
            .into_par_iter()
            .map(|seed| outcome(&variant, &arena, seed))
            .collect();
        let l_minus = MeanStd::of(outcomes.iter().map(|o| f64::from(o.l_minus)));
        let cov = MeanStd::of(outcomes.iter().map(|o| f64::from(o.coverage) * 100.0));
        let mut fronts: Vec<f32> = outcomes.iter().map(|o| o.max_front).collect();
        fronts.sort_by(f32::total_cmp);
        let median = fronts[fronts.len() / 2];
        println!(
            "| {} | {} | {:.4} ± {:.4} | {}/{seeds} | {}/{seeds} | {median:.2} | {:.1} ± {:.1} % |",
            variant.label,
            variant.arena,
            l_minus.mean,
            l_minus.std,
            outcomes.iter().filter(|o| o.collided).count(),
            outcomes.iter().filter(|o| o.at_rest).count(),
            cov.mean,
            cov.std,
        );
    }
}
