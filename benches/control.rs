//! One control cycle's compute on the host, without the link's wait: parse an `n,...` reply,
//! decide (Braitenberg, and a Q-table learner acting and learning), format the `D` command.
//!
//! Target: under 50 µs per cycle.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use khepera_robot::protocol::reading_to_unit;
use khepera_robot::{Command, Reply};
use qlearn::tabular::{QTable, QTableConfig};
use qlearn::{Braitenberg, Experience, Learner, RewardConfig, Situation};

/// Replies like the robot's: an obstacle drifting from left to right, every length of value.
fn replies() -> Vec<String> {
    (0..64u16)
        .map(|k| {
            let r: [u16; 8] =
                core::array::from_fn(|i| ((k * 37 + i as u16 * 211) % 1024) * u16::from(i != 6));
            Reply::Proximity(r).encode()
        })
        .collect()
}

fn parse(line: &str) -> Situation {
    match Reply::parse(&Command::ReadProximity, line) {
        Ok(Reply::Proximity(raw)) => raw.map(reading_to_unit),
        other => panic!("{other:?}"),
    }
}

fn cycle(c: &mut Criterion) {
    let lines = replies();
    let mut k = 0usize;
    c.bench_function("control/parse_n_reply", |b| {
        b.iter(|| {
            k = (k + 1) % lines.len();
            black_box(parse(black_box(&lines[k])))
        })
    });
    let braitenberg = Braitenberg::default();
    c.bench_function("control/cycle_braitenberg", |b| {
        b.iter(|| {
            k = (k + 1) % lines.len();
            let s = parse(black_box(&lines[k]));
            black_box(Command::set_speeds(braitenberg.command(&s)).encode())
        })
    });
    let mut q = QTable::new(QTableConfig::default(), 1);
    let reward = RewardConfig::default();
    let mut previous = parse(&lines[0]);
    let mut action = q.act(&previous, true);
    c.bench_function("control/cycle_qtable_act_learn", |b| {
        b.iter(|| {
            k = (k + 1) % lines.len();
            let s = parse(black_box(&lines[k]));
            let r = reward.reinforce(&previous, &s);
            black_box(q.learn(&Experience {
                situation: previous,
                action,
                reward: r,
                next: s,
            }));
            action = q.act(&s, true);
            previous = s;
            black_box(Command::set_speeds(action).encode())
        })
    });
}

criterion_group!(benches, cycle);
criterion_main!(benches);
