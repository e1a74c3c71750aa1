//! CPU time as the system counts it, for the benchmarks: on a loaded machine the wall clock
//! also counts the time other processes hold the cores, the CPU time does not.

use std::time::Duration;

use anyhow::Context;
use nix::sys::resource::{UsageWho, getrusage};

/// CPU time used so far by `who` (user + system).
pub fn cpu(who: UsageWho) -> anyhow::Result<Duration> {
    let usage = getrusage(who).context("getrusage")?;
    let seconds = |t: nix::sys::time::TimeVal| {
        Duration::from_secs(t.tv_sec().max(0).unsigned_abs())
            + Duration::from_micros(t.tv_usec().max(0).unsigned_abs())
    };
    Ok(seconds(usage.user_time()) + seconds(usage.system_time()))
}
