//! `khepera bench-sim`: simulator throughput with the Braitenberg vehicle in `a4`.

use std::time::Instant;

use khepera_lab::experiment::{ControllerKind, RunConfig, run_controller};
use khepera_sim::Arena;

use crate::args::BenchSimArgs;
use crate::output;

/// Times `args.steps` control steps (sense, decide, physics) on one thread.
pub fn execute(args: BenchSimArgs) -> anyhow::Result<()> {
    let config = RunConfig::new(Arena::resolve("a4")?, 1);
    let mut controller = ControllerKind::Braitenberg.build(config.seed);
    // A short warm-up so that page faults and lazy initialisation are not timed.
    run_controller(&config, 1_000, controller.as_mut())?;
    let start = Instant::now();
    let result = run_controller(&config, args.steps, controller.as_mut())?;
    let seconds = start.elapsed().as_secs_f64();
    let rate = f64::from(args.steps) / seconds;
    output::print(&format!(
        "{} control steps of the Braitenberg vehicle in a4 in {:.3} s: {:.0} steps/s on one thread \
         ({:.2} µs per step; {} avoidance moves, L- = {:.3})",
        args.steps,
        seconds,
        rate,
        1e6 / rate,
        result.indicators.avoidance_moves,
        result.indicators.l_minus()
    ));
    Ok(())
}
