//! Guards long runs: ten million control steps with a learning Q-KOHON give no NaN, no panic and
//! flat memory. Ignored in the test suite (it takes a minute in release); `scripts/soak.sh` runs
//! it and prints the peak resident set size.

use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::LearnerKind;
use khepera_sim::Arena;
use qlearn::Learner;

/// The peak resident set size of this process so far, in kB (Linux `VmHWM`).
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
#[ignore = "a soak run: scripts/soak.sh runs it in release"]
fn ten_million_steps_with_a_learning_q_kohon() {
    let steps: u64 = std::env::var("SOAK_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let config = RunConfig::new(Arena::resolve("a4").unwrap(), 1);
    let mut session = config.session().unwrap();
    let mut learner = LearnerKind::Som.build(1, 100);
    let mut rss_after_warm_up = None;
    for step in 0..steps {
        let outcome = session.learn(&mut learner, &mut |l, s| l.act(s, true));
        let command = outcome.done.command;
        assert!(command.left.abs() <= 127 && command.right.abs() <= 127);
        if step == 100_000 {
            rss_after_warm_up = peak_rss_kb();
        }
        if step % 1_000_000 == 0 {
            let q = learner.neuron_q_values().expect("Q-KOHON");
            assert!(
                q.iter().all(|v| v.is_finite()),
                "step {step}: a non-finite Q: {q:?}"
            );
            assert!(
                outcome.next.iter().all(|v| v.is_finite()),
                "step {step}: a non-finite reading"
            );
        }
    }
    let end = peak_rss_kb();
    let i = session.indicators();
    println!(
        "soak: {steps} control steps, {} avoidance moves learned, L- {:.3}, L+ {:.3}; peak RSS {} kB after warm-up, {} kB at the end",
        i.avoidance_moves,
        i.l_minus(),
        i.l_plus(),
        rss_after_warm_up.map_or("?".into(), |v| v.to_string()),
        end.map_or("?".into(), |v| v.to_string()),
    );
    if let (Some(warm), Some(end)) = (rss_after_warm_up, end) {
        assert!(
            end <= warm + 1_024,
            "memory grew from {warm} kB to {end} kB"
        );
    }
}
