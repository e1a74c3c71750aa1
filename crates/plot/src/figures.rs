//! The comparison's figures, as SVG: learning curves of L+, L- and G with ±std bands (like the
//! paper's figures 6, 10, 11, 14 and 39), the learning time per learner (figure 46), the distance
//! covered per run (figure 47), and traces after learning (figures 12 and 40).

use std::path::{Path, PathBuf};

use khepera_lab::compare::{Cell, Comparison, Subject};
use khepera_lab::error::LabError;
use khepera_lab::experiment::{CurvePoint, RunConfig};
use khepera_lab::learners::LearnerKind;
use khepera_lab::runs::run_learner;
use khepera_lab::stats::MeanStd;
use khepera_sim::Arena;
use plotters::coord::ranged1d::SegmentValue;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::PlotError;
use crate::svg::{DrawError, write_svg};

/// Control steps of the traces after learning.
pub const TRACE_STEPS: u32 = 150;
/// Runs drawn in each distance figure (the paper's figure 47 shows four).
pub const DISTANCE_RUNS: usize = 4;

/// A line chart of the figures: f64 on both axes, drawn to SVG.
type LineChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `points` as a 2-pixel line of `color`, named `label` in the legend.
fn labelled_line<'b>(
    chart: &mut LineChart<'_, 'b>,
    points: Vec<(f64, f64)>,
    color: RGBAColor,
    label: impl Into<String>,
) -> Result<(), DrawError> {
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(2)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

/// Draws the legend of the labelled lines at `position`, on a light box.
fn draw_legend<'b>(
    chart: &mut LineChart<'b, 'b>,
    position: SeriesLabelPosition,
) -> Result<(), DrawError> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()
}

/// The learning-curve figures: L+, L- and G.
const CURVE_FILES: [&str; 3] = ["l_plus.svg", "l_minus.svg", "g.svg"];

/// The learning-time chart (figure 46).
const LEARNING_TIME_FILE: &str = "learning_time.svg";

/// The distance curves of learner `k` (figure 47).
fn distance_file(k: LearnerKind) -> String {
    format!("distance_{}.svg", k.name())
}

/// The frozen path of learner `k` (figures 12, 40).
fn trace_file(k: LearnerKind) -> String {
    format!("trace_{}.svg", k.name())
}

/// Every file [`write_all`] can write into `dir`, whichever learners a comparison has, so that
/// a caller can check them before the work.
pub fn paths(dir: &Path) -> Vec<PathBuf> {
    CURVE_FILES
        .iter()
        .chain([&LEARNING_TIME_FILE])
        .map(|name| dir.join(name))
        .chain(
            LearnerKind::ALL
                .iter()
                .flat_map(|&k| [dir.join(distance_file(k)), dir.join(trace_file(k))]),
        )
        .collect()
}

/// Writes every figure of `comparison` into `dir` (created if needed); returns the files.
///
/// The learning curves average, at each learning move, the seeds still learning at that move
/// (a seed stops once it has learned), and stop where fewer than half the seeds remain.
/// Comparisons made without [`khepera_lab::compare::CompareConfig::keep_details`] have no curves
/// or learners to draw: only the learning-time chart is written.
pub fn write_all(
    dir: &Path,
    arena: &Arena,
    base: &RunConfig,
    comparison: &Comparison,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| LabError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let learners: Vec<LearnerKind> = comparison
        .rows
        .iter()
        .filter_map(|r| match r.subject {
            Subject::Learner(k) => Some(k),
            Subject::Reference(_) => None,
        })
        .collect();
    let cells_of = |k: LearnerKind| -> Vec<&Cell> {
        comparison
            .cells
            .iter()
            .filter(|c| c.subject == Subject::Learner(k))
            .collect()
    };
    let mut written = Vec::new();
    let has_curves = comparison.cells.iter().any(|c| !c.curve.is_empty());
    if has_curves {
        let curves = |f: fn(&CurvePoint) -> f32| -> Vec<(LearnerKind, Vec<MeanStd>)> {
            learners
                .iter()
                .map(|&k| (k, mean_curve(&cells_of(k), f)))
                .collect()
        };
        for (name, title, f) in [
            (
                CURVE_FILES[0],
                "L+ during learning (mean ± std over seeds)",
                (|p: &CurvePoint| p.l_plus) as fn(&CurvePoint) -> f32,
            ),
            (
                CURVE_FILES[1],
                "L- during learning (mean ± std over seeds)",
                |p: &CurvePoint| p.l_minus,
            ),
            (
                CURVE_FILES[2],
                "G during learning (mean ± std over seeds)",
                |p: &CurvePoint| p.g,
            ),
        ] {
            let path = dir.join(name);
            let y_max = if name == CURVE_FILES[2] { 1.2 } else { 1.0 };
            write_curves(&path, title, "indicator", y_max, &curves(f))?;
            written.push(path);
        }
        for &k in &learners {
            let path = dir.join(distance_file(k));
            write_distances(&path, k, &cells_of(k))?;
            written.push(path);
        }
    }
    let path = dir.join(LEARNING_TIME_FILE);
    write_learning_times(&path, comparison)?;
    written.push(path);
    for &k in &learners {
        let Some(cell) = cells_of(k).into_iter().find(|c| c.learner.is_some()) else {
            continue;
        };
        let Some(learner) = &cell.learner else {
            continue;
        };
        let mut config = base.clone();
        config.seed = cell.seed;
        config.record_trace = true;
        let mut frozen = learner.clone();
        let run = run_learner(&config, TRACE_STEPS, &mut frozen, &mut ())?;
        let state = match cell.moves_to_learn {
            Some(m) => format!("learned after {m} moves"),
            None => format!("not learned after {} moves", cell.moves),
        };
        let title = format!(
            "{} (seed {}, {state}): {TRACE_STEPS} steps, frozen",
            k.name(),
            cell.seed
        );
        let path = dir.join(trace_file(k));
        crate::trace_svg::write_trace(&path, arena, &run.trace, &title)?;
        written.push(path);
    }
    Ok(written)
}

/// The mean and std over `cells` of `f` at each learning move, while at least half the cells
/// have that move.
fn mean_curve(cells: &[&Cell], f: fn(&CurvePoint) -> f32) -> Vec<MeanStd> {
    let need = cells.len().div_ceil(2).max(1);
    let longest = cells.iter().map(|c| c.curve.len()).max().unwrap_or(0);
    let mut out = Vec::new();
    for k in 0..longest {
        let values: Vec<f64> = cells
            .iter()
            .filter_map(|c| c.curve.get(k))
            .map(|p| f64::from(f(p)))
            .collect();
        if values.len() < need {
            break;
        }
        out.push(MeanStd::of(values));
    }
    out
}

fn write_curves(
    path: &Path,
    title: &str,
    y_desc: &str,
    y_max: f64,
    curves: &[(LearnerKind, Vec<MeanStd>)],
) -> Result<(), PlotError> {
    let x_max = curves
        .iter()
        .map(|(_, c)| c.len())
        .max()
        .unwrap_or(1)
        .max(1) as f64;
    write_svg(path, (900, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0f64..x_max, 0f64..y_max)?;
        chart
            .configure_mesh()
            .x_desc("learning moves")
            .y_desc(y_desc)
            .draw()?;
        for (i, (kind, curve)) in curves.iter().enumerate() {
            if curve.is_empty() {
                continue;
            }
            let color = Palette99::pick(i).to_rgba();
            let upper = curve
                .iter()
                .enumerate()
                .map(|(k, m)| ((k + 1) as f64, (m.mean + m.std).min(y_max)));
            let lower = curve
                .iter()
                .enumerate()
                .rev()
                .map(|(k, m)| ((k + 1) as f64, (m.mean - m.std).max(0.0)));
            let band: Vec<(f64, f64)> = upper.chain(lower).collect();
            chart.draw_series(std::iter::once(Polygon::new(band, color.mix(0.12))))?;
            let line: Vec<(f64, f64)> = curve
                .iter()
                .enumerate()
                .map(|(k, m)| ((k + 1) as f64, m.mean))
                .collect();
            labelled_line(&mut chart, line, color, kind.name())?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    })
}

fn write_distances(path: &Path, kind: LearnerKind, cells: &[&Cell]) -> Result<(), PlotError> {
    let runs: Vec<&&Cell> = cells.iter().take(DISTANCE_RUNS).collect();
    let x_max = runs.iter().map(|c| c.curve.len()).max().unwrap_or(1).max(1) as f64;
    let (lo, hi) = runs
        .iter()
        .flat_map(|c| c.curve.iter())
        .fold((0f64, 1f64), |(lo, hi), p| {
            (
                lo.min(f64::from(p.distance_mm)),
                hi.max(f64::from(p.distance_mm)),
            )
        });
    write_svg(path, (900, 560), |root| {
        let title = format!(
            "{}: distance covered during learning, {} runs (figure 47)",
            kind.name(),
            runs.len()
        );
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0f64..x_max, (lo * 1.05)..(hi * 1.05))?;
        chart
            .configure_mesh()
            .x_desc("learning moves")
            .y_desc("net forward distance (mm)")
            .draw()?;
        for (i, cell) in runs.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let line: Vec<(f64, f64)> = cell
                .curve
                .iter()
                .enumerate()
                .map(|(k, p)| ((k + 1) as f64, f64::from(p.distance_mm)))
                .collect();
            let label = match cell.moves_to_learn {
                Some(m) => format!("seed {} (learned at {m})", cell.seed),
                None => format!("seed {} (never)", cell.seed),
            };
            labelled_line(&mut chart, line, color, label)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })
}

fn write_learning_times(path: &Path, comparison: &Comparison) -> Result<(), PlotError> {
    let cap = f64::from(comparison.config.budget) * comparison.config.seconds_per_move;
    let bars: Vec<(&'static str, Option<f64>)> = comparison
        .rows
        .iter()
        .filter(|r| matches!(r.subject, Subject::Learner(_)))
        .map(|r| (r.subject.name(), r.learning_time_s))
        .collect();
    let n = bars.len().max(1) as u32;
    write_svg(path, (900, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Median learning time (robot s, 0.4 s per real move; grey: never within the budget)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((0u32..(n - 1).max(1)).into_segmented(), 0f64..cap * 1.08)?;
        let names: Vec<&str> = bars.iter().map(|(name, _)| *name).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n as usize)
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                    names.get(*i as usize).unwrap_or(&"").to_string()
                }
                SegmentValue::Last => String::new(),
            })
            .y_desc("learning time (s)")
            .draw()?;
        chart.draw_series(bars.iter().enumerate().map(|(i, (_, t))| {
            let i = i as u32;
            let (height, style) = match t {
                Some(t) => (*t, Palette99::pick(i as usize).filled()),
                None => (cap, RGBColor(190, 190, 190).filled()),
            };
            let mut bar = Rectangle::new(
                [
                    (SegmentValue::Exact(i), 0.0),
                    (SegmentValue::Exact(i + 1), height),
                ],
                style,
            );
            bar.set_margin(0, 0, 12, 12);
            bar
        }))?;
        chart.draw_series(bars.iter().enumerate().map(|(i, (_, t))| {
            let label = t.map_or_else(|| "never".to_string(), |t| format!("{t:.0} s"));
            let y = t.unwrap_or(cap);
            Text::new(
                label,
                (SegmentValue::CenterOf(i as u32), y + cap * 0.01),
                TextStyle::from(("sans-serif", 14)).pos(Pos::new(HPos::Center, VPos::Bottom)),
            )
        }))?;
        Ok(())
    })
}
