//! `khepera bench-sim`: simulator throughput (wall clock and CPU time) with the Braitenberg
//! vehicle in `a4`, then in a 2 × 2 m generated arena with 50 pillars.

use std::time::Instant;

use nix::sys::resource::UsageWho;

use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_lab::readings::Readings;
use khepera_lab::runs::run_controller;
use khepera_sim::Arena;

use crate::args::BenchSimArgs;
use crate::cpu_time::cpu;
use crate::output;

/// Control steps per run. The Braitenberg vehicle can come to rest where its two sides balance;
/// a resting robot needs no collision casts, so one long run would flatter the simulator.
/// Successive seeds restart it from the arena's start poses instead.
const STEPS_PER_RUN: u32 = 500;

/// The arenas timed, in order: the paper's, and a large generated one (50 obstacles).
const ARENAS: [&str; 2] = ["a4", "gen:pillars:8:2000x2000"];

/// Times `args.steps` control steps (sense, decide, physics) on one thread in each arena.
pub fn execute(args: BenchSimArgs) -> anyhow::Result<()> {
    for name in ARENAS {
        bench(&args, name)?;
    }
    Ok(())
}

/// Times `args.steps` control steps in the arena `name`.
fn bench(args: &BenchSimArgs, name: &str) -> anyhow::Result<()> {
    let arena = Arena::resolve(name)?;
    let runs = args.steps.div_ceil(STEPS_PER_RUN);
    // A short warm-up so that page faults and lazy initialisation are not timed.
    let sim = args.robot_model.sim_config();
    let readings = Readings {
        robot: args.robot_model,
        ..Readings::default()
    };
    let config = |seed| RunConfig {
        sim: sim.clone(),
        readings,
        ..RunConfig::new(arena.clone(), seed)
    };
    let warm = config(0);
    run_controller(
        &warm,
        1_000,
        ControllerKind::Braitenberg
            .build_with(0, &readings)
            .as_mut(),
        &mut (),
    )?;
    let configs: Vec<RunConfig> = (0..u64::from(runs)).map(|seed| config(seed + 1)).collect();
    let mut moved_mm = 0.0f64;
    let mut steps = 0u64;
    let (start, cpu_start) = (Instant::now(), cpu(UsageWho::RUSAGE_SELF)?);
    for config in &configs {
        let mut controller = ControllerKind::Braitenberg.build_with(config.seed, &readings);
        let result = run_controller(config, STEPS_PER_RUN, controller.as_mut(), &mut ())?;
        moved_mm += f64::from(result.indicators.distance_mm.abs());
        steps += u64::from(result.indicators.steps);
    }
    let seconds = start.elapsed().as_secs_f64();
    let cpu_seconds = (cpu(UsageWho::RUSAGE_SELF)? - cpu_start).as_secs_f64();
    let rate = steps as f64 / seconds;
    output::print(&format!(
        "{steps} control steps of the {} Braitenberg vehicle in {name} ({runs} runs of {STEPS_PER_RUN} from \
         the arena's start poses) in {seconds:.3} s: {rate:.0} steps/s on one thread ({:.2} µs per \
         step; mean |distance| per run {:.0} mm); CPU {cpu_seconds:.3} s, {:.0} steps per CPU second",
        args.robot_model,
        1e6 / rate,
        moved_mm / f64::from(runs),
        steps as f64 / cpu_seconds.max(1e-9)
    ))?;
    Ok(())
}
