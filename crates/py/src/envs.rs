//! `EnvCore` and `VecEnvCore`: the Rust side of `KheperaAvoidEnv` and its vector version.

use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use pyo3::exceptions::PyAssertionError;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};
use qlearn::{WheelCommand, actions};

use crate::convert;
use crate::env::{EnvCore as Core, StepMode, Transition};
use crate::errors::{self, InputError};
use crate::step_info::StepInfo;
use crate::vec_info::{AllTrue, InfoColumns, KeptInfo, Row, Template, key, matrix};

/// From how many environments a vector step is split over rayon's threads by default.
const PARALLEL_FROM: usize = 64;

/// Full speed of the action sets, Khepera units (`qlearn::actions::SPEEDS`).
pub const MAX_SPEED: i16 = 10;

pub(crate) fn resolve_arena(name: &str) -> PyResult<khepera_sim::Arena> {
    khepera_sim::Arena::resolve(name).map_err(errors::arena)
}

fn mode(name: &str) -> PyResult<StepMode> {
    StepMode::from_name(name).ok_or_else(|| {
        errors::config(format!(
            "step_mode must be \"avoidance\" or \"raw\", not {name:?}"
        ))
    })
}

/// A continuous action, each motor a fraction of full speed, as a command: values outside
/// [-1, 1] are clipped to it (as the robot clips its speeds), a NaN is an `InputError`.
fn wheels(left: f32, right: f32) -> PyResult<WheelCommand> {
    if left.is_nan() || right.is_nan() {
        return Err(InputError::new_err(format!(
            "a continuous action is two numbers in [-1, 1], not ({left}, {right})"
        )));
    }
    let scale = f32::from(MAX_SPEED);
    Ok(WheelCommand::from_f32(
        left.clamp(-1.0, 1.0) * scale,
        right.clamp(-1.0, 1.0) * scale,
        MAX_SPEED,
    ))
}

/// A step's info dict: its [`StepInfo`] and the pose, a numpy array.
fn info<'py>(py: Python<'py>, env: &Core, t: Option<&Transition>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let pose = env.pose();
    let pose = [pose.x, pose.y, pose.heading].map(f64::from);
    d.set_item("pose", PyArray1::from_slice(py, &pose))?;
    let step = pythonize::pythonize(py, &StepInfo::new(env, t)).map_err(PyErr::from)?;
    d.update(step.cast::<pyo3::types::PyMapping>()?)?;
    Ok(d)
}

/// One simulated Khepera under the paper's arbitration (the Rust side of `KheperaAvoidEnv`).
#[pyclass(module = "khepera_rl._core")]
pub struct EnvCore {
    inner: Core,
}

impl EnvCore {
    fn transition<'py>(
        &self,
        py: Python<'py>,
        t: Transition,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, Bound<'py, PyDict>)> {
        Ok((
            PyArray1::from_slice(py, &t.obs),
            f64::from(t.reward.value()),
            info(py, &self.inner, Some(&t))?,
        ))
    }
}

#[pymethods]
impl EnvCore {
    #[new]
    #[pyo3(signature = (arena = crate::convert::Place::named("a4"), step_mode = "avoidance", max_forward_steps = 200, random_start = true, seed = 0, forbid = crate::convert::Place::named("none"), reward = "paper", robot_model = "khepera1"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        arena: crate::convert::Place,
        step_mode: &str,
        #[pyo3(from_py_with = crate::convert::int)] max_forward_steps: i128,
        random_start: bool,
        #[pyo3(from_py_with = crate::convert::int)] seed: i128,
        forbid: crate::convert::Place,
        reward: &str,
        robot_model: &str,
    ) -> PyResult<Self> {
        let sim_config = crate::readings::robot(robot_model)?.sim_config();
        let arena = arena.as_str();
        let forbid = forbid.as_str();
        let max_forward_steps = convert::count("max_forward_steps", max_forward_steps, 0)?;
        let seed = convert::seed("seed", seed)?;
        let arena = resolve_arena(arena)?;
        let mut inner = Core::new(
            arena,
            mode(step_mode)?,
            max_forward_steps,
            random_start,
            seed,
            sim_config,
        )?;
        inner.set_reward(crate::readings::reward(forbid, reward)?);
        Ok(Self { inner })
    }

    /// Starts an episode seeded with `seed`; returns the first observation and the info dict.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, Bound<'py, PyDict>)> {
        let obs = self.inner.reset(seed)?;
        Ok((PyArray1::from_slice(py, &obs), info(py, &self.inner, None)?))
    }

    /// One step with action `action` of the tabular set (0-24).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::int)] action: i128,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, Bound<'py, PyDict>)> {
        let command = convert::action_index(action)?;
        let t = self.inner.step(command);
        self.transition(py, t)
    }

    /// One step with continuous motor commands, each in [-1, 1] (full speed backwards to
    /// forwards).
    fn step_continuous<'py>(
        &mut self,
        py: Python<'py>,
        left: f32,
        right: f32,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, Bound<'py, PyDict>)> {
        let t = self.inner.step(wheels(left, right)?);
        self.transition(py, t)
    }

    /// An independent copy in the same state: the simulator, the episode and its indicators
    /// are copied, not replayed, so a copy costs the same at any point of an episode.
    fn copy(&self) -> Self {
        Self {
            inner: self.inner.clone(),
        }
    }

    /// The robot's pose: (x mm, y mm, heading rad).
    fn pose(&self) -> (f32, f32, f32) {
        let p = self.inner.pose();
        (p.x, p.y, p.heading)
    }

    /// The current observation.
    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &self.inner.obs())
    }

    /// The arena's name.
    #[getter]
    fn arena_name(&self) -> String {
        self.inner.arena().name.clone()
    }

    /// A top-down picture, `width` pixels wide: uint8 array (height, width, 3).
    #[pyo3(signature = (width = 256))]
    fn render_rgb<'py>(
        &mut self,
        py: Python<'py>,
        width: usize,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        if !(16..=4096).contains(&width) {
            return Err(errors::config(format!(
                "render width must be 16-4096 pixels, not {width}"
            )));
        }
        let (h, w, bytes) = self.inner.render_rgb(width);
        let array = numpy::ndarray::Array3::from_shape_vec((h, w, 3), bytes)
            .map_err(|e| errors::config(e.to_string()))?;
        Ok(array.into_pyarray(py))
    }

    /// A character picture of the arena with the robot and its readings.
    #[pyo3(signature = (columns = 60))]
    fn render_ansi(&self, columns: usize) -> PyResult<String> {
        if !(8..=400).contains(&columns) {
            return Err(errors::config(format!(
                "ansi width must be 8-400 columns, not {columns}"
            )));
        }
        Ok(self.inner.render_ansi(columns))
    }
}

/// When a truncated environment starts its next episode: Gymnasium's `AutoresetMode`, by its
/// value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Autoreset {
    /// At the step after the truncation, which returns the new first observation, reward 0.
    NextStep,
    /// Within the step that truncates it; the last observation and info go to `final_obs` and
    /// `final_info`.
    SameStep,
    /// Never: the caller resets it, and stepping it before is an error.
    Disabled,
}

impl Autoreset {
    fn from_name(name: &str) -> PyResult<Self> {
        match name {
            "NextStep" => Ok(Self::NextStep),
            "SameStep" => Ok(Self::SameStep),
            "Disabled" => Ok(Self::Disabled),
            _ => Err(errors::config(format!(
                "autoreset_mode must be \"NextStep\", \"SameStep\" or \"Disabled\", not {name:?}"
            ))),
        }
    }
}

/// One environment of the vector env: its core, its episode's step count, whether it was
/// truncated at the previous step, and the seed its next episode starts with.
struct Slot {
    env: Core,
    elapsed: u32,
    needs_reset: bool,
    next_seed: u64,
}

/// What one environment's share of a vector step gave.
struct Outcome {
    obs: qlearn::Situation,
    reward: f64,
    truncated: bool,
    row: Row,
    /// `SameStep`: the observation and info of the episode that ended in this step.
    ended: Option<(qlearn::Situation, Row)>,
    /// Whether the environment started an episode with its next seed.
    seeded: bool,
}

impl Slot {
    fn row(&self, t: Option<&Transition>) -> Row {
        let p = self.env.pose();
        Row {
            pose: [p.x, p.y, p.heading].map(f64::from),
            info: StepInfo::new(&self.env, t),
        }
    }

    /// Starts an episode seeded with `seed`.
    fn reset(&mut self, seed: u64) -> PyResult<qlearn::Situation> {
        let obs = self.env.reset(seed)?;
        self.elapsed = 0;
        self.needs_reset = false;
        Ok(obs)
    }

    /// The state after a reset, as an outcome.
    fn restarted(&mut self, seed: u64) -> PyResult<Outcome> {
        let obs = self.reset(seed)?;
        Ok(Outcome {
            obs,
            reward: 0.0,
            truncated: false,
            row: self.row(None),
            ended: None,
            seeded: false,
        })
    }

    /// One vector step of this environment under `mode`, episodes truncated after `max` steps.
    fn step(&mut self, command: WheelCommand, mode: Autoreset, max: u32) -> PyResult<Outcome> {
        if self.needs_reset && mode == Autoreset::NextStep {
            let mut o = self.restarted(self.next_seed)?;
            o.seeded = true;
            return Ok(o);
        }
        let t = self.env.step(command);
        self.elapsed += 1;
        let truncated = self.elapsed >= max;
        let reward = f64::from(t.reward.value());
        if truncated && mode == Autoreset::SameStep {
            let ended = (t.obs, self.row(Some(&t)));
            let mut o = self.restarted(self.next_seed)?;
            o.reward = reward;
            o.truncated = true;
            o.ended = Some(ended);
            o.seeded = true;
            return Ok(o);
        }
        self.needs_reset = truncated;
        Ok(Outcome {
            obs: t.obs,
            reward,
            truncated,
            row: self.row(Some(&t)),
            ended: None,
            seeded: false,
        })
    }
}

/// The environments, each behind its own lock so that a step can hand them to another
/// thread; a lock is only ever contended by the two threads of one split step.
type Slots = Arc<[Mutex<Slot>]>;

fn lock(slot: &Mutex<Slot>) -> MutexGuard<'_, Slot> {
    // A panic while stepping is a bug that already reached Python; the state is still whole.
    slot.lock().unwrap_or_else(PoisonError::into_inner)
}

/// One split step: the environments are claimed one at a time, by the calling thread and by
/// the helpers given to rayon's pool, so that a helper that starts late (a busy machine) finds
/// nothing left and the caller never waits for it to be scheduled; it only waits for the
/// environments a helper has claimed.
struct Batch<I, R, F> {
    slots: Slots,
    inputs: Vec<I>,
    out: Vec<Mutex<Option<R>>>,
    next: AtomicUsize,
    done: AtomicUsize,
    f: F,
}

impl<I, R, F: Fn(&mut Slot, &I) -> R> Batch<I, R, F> {
    fn work(&self) {
        loop {
            let i = self.next.fetch_add(1, Ordering::AcqRel);
            let Some(input) = self.inputs.get(i) else {
                return;
            };
            let r = (self.f)(&mut lock(&self.slots[i]), input);
            *self.out[i].lock().unwrap_or_else(PoisonError::into_inner) = Some(r);
            self.done.fetch_add(1, Ordering::AcqRel);
        }
    }
}

/// Runs `f` on every slot with its input and appends the results to `out` in order: on the
/// calling thread alone with `threads` 1, else with `threads - 1` helpers from rayon's pool.
fn split<I, R, F>(slots: &mut Slots, inputs: Vec<I>, threads: usize, f: F, out: &mut Vec<R>)
where
    I: Send + Sync + 'static,
    R: Send + 'static,
    F: Fn(&mut Slot, &I) -> R + Send + Sync + 'static,
{
    if threads <= 1 || slots.len() < 2 {
        // Once the helpers of a split step have let go of the slots (always, but for an
        // instant after such a step), one thread reaches them without the locks' atomics.
        if let Some(slots) = Arc::get_mut(slots) {
            let each = |(s, i): (&mut Mutex<Slot>, &I)| {
                f(s.get_mut().unwrap_or_else(PoisonError::into_inner), i)
            };
            out.extend(slots.iter_mut().zip(&inputs).map(each));
        } else {
            out.extend(slots.iter().zip(&inputs).map(|(s, i)| f(&mut lock(s), i)));
        }
        return;
    }
    let n = inputs.len();
    let batch = Arc::new(Batch {
        slots: Arc::clone(slots),
        out: (0..n).map(|_| Mutex::new(None)).collect(),
        inputs,
        next: AtomicUsize::new(0),
        done: AtomicUsize::new(0),
        f,
    });
    for _ in 1..threads {
        let helper = Arc::clone(&batch);
        rayon::spawn(move || helper.work());
    }
    batch.work();
    while batch.done.load(Ordering::Acquire) < n {
        std::thread::yield_now();
    }
    out.extend(batch.out.iter().map(|o| {
        o.lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take()
            .expect("every environment was stepped")
    }));
}

/// The arrays a vector step returns, kept from step to step: with `copy` off, the step writes
/// into them and returns them.
struct Buffers {
    obs: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    info: KeptInfo,
    /// The mask of a key every environment reported.
    all: AllTrue,
    /// The dict a complete step's info is a copy of, with `copy` on.
    template: Template,
}

/// N simulated robots stepped together in Rust, with the GIL released (the Rust side of
/// `KheperaAvoidVectorEnv`): episodes are truncated after `max_episode_steps` steps and
/// restarted as `autoreset_mode` says, each with the seed the caller set for that
/// environment's next episode (`set_next_seed`).
#[pyclass(module = "khepera_rl._core")]
pub struct VecEnvCore {
    slots: Slots,
    max_episode_steps: u32,
    autoreset: Autoreset,
    /// How many threads share a step (1: the calling thread alone).
    chunks: usize,
    copy: bool,
    buffers: Buffers,
    /// The environments that started an episode with their next seed since
    /// `take_used_seeds`.
    used_seeds: Vec<usize>,
    /// A complete step's values, gathered before they are copied into arrays: kept from step
    /// to step (a complete step writes every value), so that a step allocates no column.
    scratch: Scratch,
    /// What each environment's share of the step gave, kept for the next step's.
    outcomes: Vec<PyResult<Outcome>>,
}

/// The values of a complete step, before the arrays.
struct Scratch {
    obs: Vec<f32>,
    rewards: Vec<f64>,
    truncated: Vec<bool>,
    info: InfoColumns,
}

type VecStep<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
);

impl VecEnvCore {
    fn n(&self) -> usize {
        self.slots.len()
    }

    /// The observations as a new (N, 8) array.
    fn obs_array<'py>(py: Python<'py>, obs: &[f32]) -> Bound<'py, PyArray2<f32>> {
        matrix(py, obs, [obs.len() / 8, 8])
    }

    fn step_commands<'py>(
        &mut self,
        py: Python<'py>,
        commands: Vec<WheelCommand>,
    ) -> PyResult<VecStep<'py>> {
        let n = self.n();
        if commands.len() != n {
            return Err(InputError::new_err(format!(
                "step() takes one action per environment: {n} actions, not {}",
                commands.len()
            )));
        }
        // Only without autoreset can an environment still wait for its reset.
        if self.autoreset == Autoreset::Disabled
            && let Some(i) = self.slots.iter().position(|s| lock(s).needs_reset)
        {
            return Err(PyAssertionError::new_err(format!(
                "environment {i} was truncated at the previous step: with autoreset_mode \
                 Disabled, reset it first (reset(options={{\"reset_mask\": mask}}))"
            )));
        }
        let (mode, max, chunks) = (self.autoreset, self.max_episode_steps, self.chunks);
        let slots = &mut self.slots;
        // The outcomes' vector is kept from step to step: at 16 environments it is a few KB,
        // an allocation of the size that makes glibc's malloc consolidate its free lists.
        let mut out = std::mem::take(&mut self.outcomes);
        out.clear();
        let step = move |s: &mut Slot, &c: &WheelCommand| s.step(c, mode, max);
        py.detach(|| split(slots, commands, chunks, step, &mut out));
        let result = self.outputs(py, &out);
        out.clear();
        self.outcomes = out;
        result
    }

    /// The outputs of a step from each environment's outcome, in order.
    fn outputs<'py>(
        &mut self,
        py: Python<'py>,
        out: &[PyResult<Outcome>],
    ) -> PyResult<VecStep<'py>> {
        let n = out.len();
        for (i, o) in out.iter().enumerate() {
            match o {
                Ok(o) if o.seeded => self.used_seeds.push(i),
                Ok(_) => {}
                Err(e) => return Err(e.clone_ref(py)),
            }
        }
        let outcomes = || out.iter().flatten();
        // Nearly every step: every environment stepped (none reset, none ended).
        if outcomes().all(|o| o.row.info.step.is_some()) {
            return self.complete(py, outcomes());
        }
        let mut obs = vec![0.0; n * 8];
        let mut rewards = vec![0.0; n];
        let mut truncated = vec![false; n];
        let mut info = InfoColumns::new(n);
        let mut ended: Option<(InfoColumns, Vec<Option<qlearn::Situation>>)> = None;
        for (i, o) in outcomes().enumerate() {
            obs[8 * i..8 * i + 8].copy_from_slice(&o.obs);
            rewards[i] = o.reward;
            truncated[i] = o.truncated;
            info.set(i, &o.row);
            if let Some((last_obs, last_row)) = &o.ended {
                let (cols, last) =
                    ended.get_or_insert_with(|| (InfoColumns::new(n), vec![None; n]));
                cols.set(i, last_row);
                last[i] = Some(*last_obs);
            }
        }
        let all = &self.buffers.all;
        let mut entries = info.entries(py, all)?;
        if let Some((cols, last)) = ended {
            let mask: Vec<bool> = last.iter().map(Option::is_some).collect();
            let objects = numpy::ndarray::Array1::from_iter(last.iter().map(|o| match o {
                Some(o) => PyArray1::from_slice(py, o).into_any().unbind(),
                None => py.None(),
            }));
            let objects = PyArray1::from_owned_object_array(py, objects).into_any();
            entries.push((key!(py, "final_obs"), objects));
            entries.push((key!(py, "_final_obs"), all.or_new(py, &mask)));
            entries.push((key!(py, "final_info"), cols.into_dict(py, all)?.into_any()));
            entries.push((key!(py, "_final_info"), all.or_new(py, &mask)));
        }
        let info = entries.into_py_dict(py)?;
        if self.copy {
            return Ok((
                Self::obs_array(py, &obs),
                PyArray1::from_slice(py, &rewards),
                PyArray1::from_slice(py, &vec![false; n]),
                PyArray1::from_slice(py, &truncated),
                info,
            ));
        }
        let b = &self.buffers;
        let (o, r, te, tr) = (
            b.obs.bind(py),
            b.rewards.bind(py),
            b.terminated.bind(py),
            b.truncated.bind(py),
        );
        fill(o, &obs)?;
        fill(r, &rewards)?;
        fill(tr, &truncated)?;
        Ok((o.clone(), r.clone(), te.clone(), tr.clone(), info))
    }

    /// The outputs of a step where every environment stepped, gathered in the scratch
    /// columns: new arrays (`copy` on) or the kept ones, the info's masks the all-true array.
    fn complete<'py, 'o>(
        &mut self,
        py: Python<'py>,
        outcomes: impl Iterator<Item = &'o Outcome>,
    ) -> PyResult<VecStep<'py>> {
        let w = &mut self.scratch;
        for (i, o) in outcomes.enumerate() {
            w.obs[8 * i..8 * i + 8].copy_from_slice(&o.obs);
            w.rewards[i] = o.reward;
            w.truncated[i] = o.truncated;
            w.info.set(i, &o.row);
        }
        let b = &self.buffers;
        if self.copy {
            return Ok((
                Self::obs_array(py, &w.obs),
                PyArray1::from_slice(py, &w.rewards),
                PyArray1::zeros(py, w.rewards.len(), false),
                PyArray1::from_slice(py, &w.truncated),
                b.template.fresh(py, &w.info)?,
            ));
        }
        let (o, r, te, tr) = (
            b.obs.bind(py),
            b.rewards.bind(py),
            b.terminated.bind(py),
            b.truncated.bind(py),
        );
        fill(o, &w.obs)?;
        fill(r, &w.rewards)?;
        fill(tr, &w.truncated)?;
        let info = b.info.write(py, &w.info)?;
        Ok((o.clone(), r.clone(), te.clone(), tr.clone(), info))
    }

    /// Resets the environments of `mask` (all of them with `None`), environment `i` with
    /// `seeds[i]`; returns every observation and the info of the environments reset.
    fn reset_where<'py>(
        &mut self,
        py: Python<'py>,
        mask: Option<Vec<bool>>,
        seeds: Vec<u64>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let n = self.n();
        let mask = mask.unwrap_or_else(|| vec![true; n]);
        if mask.len() != n || seeds.len() != n {
            return Err(errors::config(format!(
                "reset takes one seed (and one mask entry) per environment ({n}), not {} and {}",
                seeds.len(),
                mask.len()
            )));
        }
        let inputs: Vec<(bool, u64)> = mask.iter().copied().zip(seeds).collect();
        let chunks = self.chunks;
        let slots = &mut self.slots;
        let mut out = Vec::with_capacity(n);
        let reset = |s: &mut Slot, &(m, seed): &(bool, u64)| m.then(|| s.restarted(seed));
        py.detach(|| split(slots, inputs, chunks, reset, &mut out));
        let mut obs = vec![0.0; n * 8];
        let mut info = InfoColumns::new(n);
        for (i, o) in out.into_iter().enumerate() {
            if let Some(o) = o {
                info.set(i, &o?.row);
            }
            obs[8 * i..8 * i + 8].copy_from_slice(&lock(&self.slots[i]).env.obs());
        }
        let obs = if self.copy {
            Self::obs_array(py, &obs)
        } else {
            let o = self.buffers.obs.bind(py);
            fill(o, &obs)?;
            o.clone()
        };
        Ok((obs, info.into_dict(py, &self.buffers.all)?))
    }
}

/// Writes `values` into the persistent array `array`.
fn fill<T: numpy::Element + Copy, D: numpy::ndarray::Dimension>(
    array: &Bound<'_, numpy::PyArray<T, D>>,
    values: &[T],
) -> PyResult<()> {
    let mut array = array.readwrite();
    let slice = array
        .as_slice_mut()
        .map_err(|e| errors::config(e.to_string()))?;
    slice.copy_from_slice(values);
    Ok(())
}

#[pymethods]
impl VecEnvCore {
    #[new]
    #[pyo3(signature = (num_envs, arena = crate::convert::Place::named("a4"), step_mode = "avoidance", max_forward_steps = 200, random_start = true, max_episode_steps = 500, parallel = None, seed = 0, forbid = crate::convert::Place::named("none"), reward = "paper", robot_model = "khepera1", autoreset_mode = "NextStep", copy = true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = crate::convert::int)] num_envs: i128,
        arena: crate::convert::Place,
        step_mode: &str,
        #[pyo3(from_py_with = crate::convert::int)] max_forward_steps: i128,
        random_start: bool,
        #[pyo3(from_py_with = crate::convert::int)] max_episode_steps: i128,
        parallel: Option<bool>,
        #[pyo3(from_py_with = crate::convert::int)] seed: i128,
        forbid: crate::convert::Place,
        reward: &str,
        robot_model: &str,
        autoreset_mode: &str,
        copy: bool,
    ) -> PyResult<Self> {
        let sim_config = crate::readings::robot(robot_model)?.sim_config();
        let arena = arena.as_str();
        let forbid = forbid.as_str();
        let num_envs: usize = convert::within("num_envs", num_envs, 1, 65_536)?;
        let max_forward_steps = convert::count("max_forward_steps", max_forward_steps, 0)?;
        let max_episode_steps = convert::count("max_episode_steps", max_episode_steps, 1)?;
        let seed = convert::seed("seed", seed)?;
        let autoreset = Autoreset::from_name(autoreset_mode)?;
        let arena = resolve_arena(arena)?;
        let mode = mode(step_mode)?;
        let reward = crate::readings::reward(forbid, reward)?;
        // One set of colliders for every environment: the first builds it, the others share it.
        let first = Core::new(
            arena,
            mode,
            max_forward_steps,
            random_start,
            seed,
            sim_config,
        )?;
        let slots = (0..num_envs)
            .map(|i| {
                let seed = seed.wrapping_add(i as u64);
                if i == 0 {
                    Ok(first.clone())
                } else {
                    first.sibling(seed)
                }
                .map(|mut env| {
                    env.set_reward(reward);
                    Mutex::new(Slot {
                        env,
                        elapsed: 0,
                        needs_reset: false,
                        next_seed: seed,
                    })
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let slots: Slots = slots.into();
        let threads = rayon::current_num_threads();
        // Measured (docs/PERFORMANCE.md, the runs): on the loaded two-core machine a second
        // thread paid in most runs from PARALLEL_FROM environments, in a minority at 16.
        let parallel = parallel.unwrap_or(num_envs >= PARALLEL_FROM && threads > 1);
        let all = AllTrue::new(py, num_envs)?;
        Ok(Self {
            slots,
            max_episode_steps,
            autoreset,
            chunks: if parallel { threads.min(num_envs) } else { 1 },
            copy,
            buffers: Buffers {
                obs: PyArray2::zeros(py, [num_envs, 8], false).unbind(),
                rewards: PyArray1::zeros(py, num_envs, false).unbind(),
                terminated: PyArray1::zeros(py, num_envs, false).unbind(),
                truncated: PyArray1::zeros(py, num_envs, false).unbind(),
                info: KeptInfo::new(py, num_envs, &all)?,
                template: Template::new(py, &all)?,
                all,
            },
            used_seeds: Vec::new(),
            outcomes: Vec::with_capacity(num_envs),
            scratch: Scratch {
                obs: vec![0.0; num_envs * 8],
                rewards: vec![0.0; num_envs],
                truncated: vec![false; num_envs],
                info: InfoColumns::new(num_envs),
            },
        })
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.n()
    }

    /// Whether a step is split over rayon's threads.
    #[getter]
    fn parallel(&self) -> bool {
        self.chunks > 1
    }

    /// Sets the seed of environment `index`'s next episode (the one an autoreset starts).
    fn set_next_seed(&mut self, index: usize, seed: u64) -> PyResult<()> {
        let n = self.n();
        let slot = self.slots.get(index).ok_or_else(|| {
            errors::config(format!(
                "environment {index} does not exist (num_envs = {n})"
            ))
        })?;
        lock(slot).next_seed = seed;
        Ok(())
    }

    /// Whether an environment started an episode with its next seed since `take_used_seeds`
    /// (a step's check, cheaper than the call).
    #[getter]
    fn seeds_used(&self) -> bool {
        !self.used_seeds.is_empty()
    }

    /// The environments that started an episode with their next seed since the last call, in
    /// order (each needs a new next seed).
    fn take_used_seeds(&mut self) -> Vec<usize> {
        std::mem::take(&mut self.used_seeds)
    }

    /// Resets every environment, environment `i` with `seeds[i]`; returns the observations
    /// and the info (every environment reporting its state).
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: PyReadonlyArray1<'py, u64>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        self.reset_where(py, None, seeds.as_array().to_vec())
    }

    /// Resets the environments of `mask` (bool, shape (N,)), environment `i` with `seeds[i]`
    /// (the other entries are not used); the others keep their episodes. Returns every
    /// observation and the info of the environments reset.
    fn reset_some<'py>(
        &mut self,
        py: Python<'py>,
        mask: PyReadonlyArray1<'py, bool>,
        seeds: PyReadonlyArray1<'py, u64>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let mask = mask.as_array().to_vec();
        self.reset_where(py, Some(mask), seeds.as_array().to_vec())
    }

    /// One step of every environment with discrete actions (int64 array of shape (N,), 0-24),
    /// the autoresets included. Returns (obs, rewards, terminated, truncated, info), the info
    /// in Gymnasium's vector layout.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyArray1<i64>>,
    ) -> PyResult<VecStep<'py>> {
        // A copy of the actions (a contiguous array, as the action space samples it) is made
        // without rust-numpy's borrow bookkeeping, which a read-only view would go through.
        let actions = match actions.to_vec() {
            Ok(a) => a,
            Err(_) => actions.readonly().as_array().to_vec(),
        };
        let commands = actions
            .into_iter()
            .map(|a| convert::action_index(i128::from(a)))
            .collect::<PyResult<Vec<_>>>()?;
        self.step_commands(py, commands)
    }

    /// `step` with continuous actions (float32 array (N, 2) in [-1, 1]).
    fn step_continuous<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<VecStep<'py>> {
        let a = actions.as_array();
        if a.ncols() != 2 {
            return Err(InputError::new_err(format!(
                "continuous actions have shape (num_envs, 2), not {:?}",
                a.shape()
            )));
        }
        let commands = a
            .rows()
            .into_iter()
            .map(|r| wheels(r[0], r[1]))
            .collect::<PyResult<Vec<_>>>()?;
        self.step_commands(py, commands)
    }

    /// Steps environment `i` through `actions[:, i]` (int64, shape (T, N), discrete) in one
    /// call, with no info, no truncation and no autoreset: the simulator alone, as the
    /// benchmarks measure it. Returns the rewards, shape (T, N).
    fn rollout<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, i64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = actions.as_array();
        let n = self.n();
        if a.ncols() != n {
            return Err(InputError::new_err(format!(
                "rollout() takes one column of actions per environment: {n}, not {}",
                a.ncols()
            )));
        }
        let columns = a
            .columns()
            .into_iter()
            .map(|c| {
                c.iter()
                    .map(|&x| convert::action_index(i128::from(x)))
                    .collect::<PyResult<Vec<_>>>()
            })
            .collect::<PyResult<Vec<_>>>()?;
        let chunks = self.chunks;
        let slots = &mut self.slots;
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(n);
        let steps = |s: &mut Slot, commands: &Vec<WheelCommand>| {
            commands
                .iter()
                .map(|&c| f64::from(s.env.step(c).reward.value()))
                .collect()
        };
        py.detach(|| split(slots, columns, chunks, steps, &mut out));
        let t = a.nrows();
        Ok(Array2::from_shape_fn((t, n), |(row, col)| out[col][row]).into_pyarray(py))
    }

    /// A picture of environment `index`.
    #[pyo3(signature = (index = 0, width = 256))]
    fn render_rgb<'py>(
        &mut self,
        py: Python<'py>,
        index: usize,
        width: usize,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let n = self.n();
        let slot = self.slots.get(index).ok_or_else(|| {
            errors::config(format!(
                "environment {index} does not exist (num_envs = {n})"
            ))
        })?;
        if !(16..=4096).contains(&width) {
            return Err(errors::config(format!(
                "render width must be 16-4096 pixels, not {width}"
            )));
        }
        let (h, w, bytes) = lock(slot).env.render_rgb(width);
        let array = numpy::ndarray::Array3::from_shape_vec((h, w, 3), bytes)
            .map_err(|e| errors::config(e.to_string()))?;
        Ok(array.into_pyarray(py))
    }
}

/// The discrete action set: (25, 2) int16 array of (left, right) speeds, by action index.
#[pyfunction]
pub fn action_table(py: Python<'_>) -> Bound<'_, PyArray2<i16>> {
    let mut a = Array2::zeros((actions::ACTIONS, 2));
    for i in 0..actions::ACTIONS {
        let c = actions::command(i);
        a[(i, 0)] = c.left;
        a[(i, 1)] = c.right;
    }
    a.into_pyarray(py)
}
