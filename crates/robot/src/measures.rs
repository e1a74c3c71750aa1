//! What a run of the control loop measured, as reported: `khepera control`'s JSON and its
//! table are both produced from [`ControlMeasures`].

use std::time::Duration;

use qlearn::IndicatorReport;
use serde::Serialize;

use crate::control::{ControlReport, Ending};
use crate::serial::LinkStats;
use crate::timing::Percentiles;

/// p50, p99 and the maximum of a per-cycle duration, in microseconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Micros {
    /// Median.
    pub p50: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Largest sample.
    pub max: f64,
}

impl From<&Percentiles> for Micros {
    fn from(p: &Percentiles) -> Self {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        Self {
            p50: us(p.p50),
            p99: us(p.p99),
            max: us(p.max),
        }
    }
}

/// A control run's measures: its ending, its cycle timing, its indicators and its learning.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlMeasures {
    /// `completed`, `interrupted` or `failed`.
    pub ending: &'static str,
    /// What failed, when something did.
    pub error: Option<String>,
    /// Whether the final `D,0,0` was acknowledged.
    pub motors_stopped: bool,
    /// Cycles started.
    pub cycles: u64,
    /// Cycles whose work ran past the next deadline.
    pub overruns: u64,
    /// Deadlines skipped because of overruns.
    pub skipped_deadlines: u64,
    /// Wake-up to the speed command acknowledged.
    pub latency_us: Micros,
    /// Wake-up minus deadline.
    pub jitter_us: Micros,
    /// Deciding and learning only.
    pub compute_us: Micros,
    /// The observer (a recording) after the speed command, when there was one.
    pub record_us: Option<Micros>,
    /// The paper's indicators over the run.
    pub indicators: IndicatorReport,
    /// Learning updates made.
    pub learning_updates: u64,
}

impl ControlMeasures {
    /// The measures of `report`; `recorded` says whether an observer recorded the run (then
    /// its timing is reported).
    pub fn new(report: &ControlReport, recorded: bool) -> Self {
        let t = &report.timing;
        Self {
            ending: report.ending.name(),
            error: match &report.ending {
                Ending::Failed(e) => Some(e.to_string()),
                Ending::ObserverFailed(e) => Some(e.to_string()),
                _ => None,
            },
            motors_stopped: report.stopped.is_ok(),
            cycles: t.cycles,
            overruns: t.overruns,
            skipped_deadlines: t.skipped,
            latency_us: Micros::from(&t.latency),
            jitter_us: Micros::from(&t.jitter),
            compute_us: Micros::from(&t.compute),
            record_us: recorded.then(|| Micros::from(&t.observe)),
            indicators: IndicatorReport::from(&report.indicators),
            learning_updates: report.updates,
        }
    }
}

/// A serial link's counts, as reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkReport {
    /// Commands that got a valid reply.
    pub completed: u64,
    /// Attempts that failed.
    pub failed_attempts: u64,
    /// Failed attempts whose reply did not parse.
    pub garbled: u64,
    /// Failed attempts without a reply in time.
    pub timeouts: u64,
    /// Failed attempts on a closed port or an i/o error.
    pub io_errors: u64,
    /// The share of attempts that got a valid reply.
    pub quality: f64,
}

impl From<LinkStats> for LinkReport {
    fn from(l: LinkStats) -> Self {
        Self {
            completed: l.completed,
            failed_attempts: l.failed_attempts,
            garbled: l.garbled,
            timeouts: l.timeouts,
            io_errors: l.io_errors,
            quality: l.quality(),
        }
    }
}

/// A control run as `khepera control` reports it: what ran, on what, and what it measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlSummary {
    /// The robot, as its `--robot` argument names it.
    pub robot: String,
    /// The avoidance controller's name.
    pub controller: &'static str,
    /// Whether the model learned online.
    pub learn: bool,
    /// The control period, milliseconds.
    pub period_ms: f64,
    /// The signal that ended the run, if one did.
    pub signal: Option<&'static str>,
    /// The recording, if the run was recorded.
    pub mcap: Option<std::path::PathBuf>,
    /// A serial robot's link counts.
    pub link: Option<LinkReport>,
    /// What the loop measured.
    #[serde(flatten)]
    pub measures: ControlMeasures,
}
