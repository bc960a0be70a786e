//! `TrackConfig`: the tracker's constants from Python.

use gaitrs_track::TrackConfig;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::invalid;
use crate::evaluate::{PyPefConfig, keyword_constructor};
use crate::number::{Int, Real};

/// A whole-number field: `default` when not given, else `value` checked against its range.
fn count(name: &'static str, value: Option<Int>, default: u32) -> PyResult<u32> {
    value.map_or(Ok(default), |Int(v)| TrackConfig::count(name, v).map_err(|e| invalid(e.to_string())))
}

/// The tracker's constants: the search radius r (px), Algorithm 1's γ, ε (degrees), δ and K,
/// the joints' polish (first step in degrees, rounds), whether the far arm follows the
/// walker's rhythm, the passes per frame, the failure threshold on S (absolute and relative to the
/// last frames'), the refiner (forces, or a particle filter to compare), and the PEF's constants.
#[pyclass(name = "TrackConfig", module = "gaitrs", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyTrackConfig {
    pub inner: TrackConfig,
}

#[pymethods]
impl PyTrackConfig {
    #[new]
    #[pyo3(signature = (
        *, search_radius = None, gamma = None, epsilon = None, delta = None, max_iterations = None,
        polish_step = None, polish_rounds = None, mirror_far_arm = None, passes = None, arm_passes = None, failure_score = None, failure_ratio = None, arm_rhythm = None, cut_rhythm = None, coverage_weight = None, change_window = None, particles = None, particle_layers = None,
        particle_spread = None, pef = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        search_radius: Option<Int>,
        gamma: Option<Real>,
        epsilon: Option<Real>,
        delta: Option<Real>,
        max_iterations: Option<Int>,
        polish_step: Option<Real>,
        polish_rounds: Option<Int>,
        mirror_far_arm: Option<bool>,
        passes: Option<Int>,
        arm_passes: Option<Int>,
        failure_score: Option<Real>,
        failure_ratio: Option<Real>,
        arm_rhythm: Option<Real>,
        cut_rhythm: Option<bool>,
        coverage_weight: Option<Real>,
        change_window: Option<Real>,
        particles: Option<Int>,
        particle_layers: Option<Int>,
        particle_spread: Option<Real>,
        pef: Option<&PyPefConfig>,
    ) -> PyResult<Self> {
        let d = TrackConfig::default();
        let inner = TrackConfig {
            search_radius: count("search_radius", search_radius, d.search_radius)?,
            gamma: gamma.map_or(d.gamma, |r| r.0),
            epsilon: epsilon.map_or(d.epsilon, |r| r.0),
            delta: delta.map_or(d.delta, |r| r.0),
            max_iterations: count("max_iterations", max_iterations, d.max_iterations)?,
            polish_step: polish_step.map_or(d.polish_step, |r| r.0),
            polish_rounds: count("polish_rounds", polish_rounds, d.polish_rounds)?,
            mirror_far_arm: mirror_far_arm.unwrap_or(d.mirror_far_arm),
            passes: count("passes", passes, d.passes)?,
            arm_passes: count("arm_passes", arm_passes, d.arm_passes)?,
            failure_score: failure_score.map_or(d.failure_score, |r| r.0),
            failure_ratio: failure_ratio.map_or(d.failure_ratio, |r| r.0),
            arm_rhythm: arm_rhythm.map_or(d.arm_rhythm, |r| r.0),
            cut_rhythm: cut_rhythm.unwrap_or(d.cut_rhythm),
            coverage_weight: coverage_weight.map_or(d.coverage_weight, |r| r.0),
            change_window: change_window.map_or(d.change_window, |r| r.0),
            particles: count("particles", particles, d.particles)?,
            particle_layers: count("particle_layers", particle_layers, d.particle_layers)?,
            particle_spread: particle_spread.map_or(d.particle_spread, |r| r.0),
            pef: pef.map_or(d.pef, |p| p.inner),
        };
        inner.validate().map_err(|e| invalid(e.to_string()))?;
        Ok(PyTrackConfig { inner })
    }

    /// r: the position is searched over a (2r + 1)² window, pixels.
    #[getter]
    fn search_radius(&self) -> u32 {
        self.inner.search_radius
    }

    /// γ: Algorithm 1's step is γ/(k+1) · Δθ.
    #[getter]
    fn gamma(&self) -> f64 {
        self.inner.gamma
    }

    /// ε: Algorithm 1 stops at a smaller step, degrees.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.inner.epsilon
    }

    /// δ: Algorithm 1 stops at a smaller part S.
    #[getter]
    fn delta(&self) -> f64 {
        self.inner.delta
    }

    /// K: Algorithm 1's most iterations.
    #[getter]
    fn max_iterations(&self) -> u32 {
        self.inner.max_iterations
    }

    /// The joints' polish after Algorithm 1: its first step, degrees, halved each round.
    #[getter]
    fn polish_step(&self) -> f64 {
        self.inner.polish_step
    }

    /// Rounds of the polish (0: none).
    #[getter]
    fn polish_rounds(&self) -> u32 {
        self.inner.polish_rounds
    }

    /// The far arm follows the walker's rhythm (the near arm half a cycle before) instead of
    /// its own, mostly hidden, outline.
    #[getter]
    fn mirror_far_arm(&self) -> bool {
        self.inner.mirror_far_arm
    }

    /// Passes of the hierarchical search per frame.
    #[getter]
    fn passes(&self) -> u32 {
        self.inner.passes
    }

    /// How many of the passes refine the arms (the first ones).
    #[getter]
    fn arm_passes(&self) -> u32 {
        self.inner.arm_passes
    }

    /// A tracked frame with a larger S is initialized again.
    #[getter]
    fn failure_score(&self) -> f64 {
        self.inner.failure_score
    }

    /// ... and with a larger S than this times the median S of the last frames.
    #[getter]
    fn failure_ratio(&self) -> f64 {
        self.inner.failure_ratio
    }

    /// How much the near arm is predicted from its last cycle (0: Eq. 9 alone; 1: the cycle alone).
    #[getter]
    fn arm_rhythm(&self) -> f64 {
        self.inner.arm_rhythm
    }

    /// While the walker is cut by the image's side, every joint predicted from its last cycle.
    #[getter]
    fn cut_rhythm(&self) -> bool {
        self.inner.cut_rhythm
    }

    /// Where whole poses are compared (key poses, recovery): S plus this times the silhouette's
    /// uncovered fraction (0: S alone).
    #[getter]
    fn coverage_weight(&self) -> f64 {
        self.inner.coverage_weight
    }

    /// A tracked frame's joints stay within this many times their largest change in one frame
    /// of walking at 25 frames/s of their last angles (0: anywhere in their motion range).
    #[getter]
    fn change_window(&self) -> f64 {
        self.inner.change_window
    }

    /// 0: refine by forces (Algorithm 1); N > 0: by a particle filter of N particles instead.
    #[getter]
    fn particles(&self) -> u32 {
        self.inner.particles
    }

    /// The particle filter's layers per frame (1: CONDENSATION; more: annealed).
    #[getter]
    fn particle_layers(&self) -> u32 {
        self.inner.particle_layers
    }

    /// The particle filter's noise on each joint angle, degrees.
    #[getter]
    fn particle_spread(&self) -> f64 {
        self.inner.particle_spread
    }

    /// The PEF's constants.
    #[getter]
    fn pef(&self) -> PyPefConfig {
        PyPefConfig { inner: self.inner.pef }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let (py, c) = (slf.py(), slf.get().inner);
        let kwargs = PyDict::new(py);
        kwargs.set_item("search_radius", c.search_radius)?;
        kwargs.set_item("gamma", c.gamma)?;
        kwargs.set_item("epsilon", c.epsilon)?;
        kwargs.set_item("delta", c.delta)?;
        kwargs.set_item("max_iterations", c.max_iterations)?;
        kwargs.set_item("polish_step", c.polish_step)?;
        kwargs.set_item("polish_rounds", c.polish_rounds)?;
        kwargs.set_item("mirror_far_arm", c.mirror_far_arm)?;
        kwargs.set_item("passes", c.passes)?;
        kwargs.set_item("arm_passes", c.arm_passes)?;
        kwargs.set_item("failure_score", c.failure_score)?;
        kwargs.set_item("failure_ratio", c.failure_ratio)?;
        kwargs.set_item("arm_rhythm", c.arm_rhythm)?;
        kwargs.set_item("cut_rhythm", c.cut_rhythm)?;
        kwargs.set_item("coverage_weight", c.coverage_weight)?;
        kwargs.set_item("change_window", c.change_window)?;
        kwargs.set_item("particles", c.particles)?;
        kwargs.set_item("particle_layers", c.particle_layers)?;
        kwargs.set_item("particle_spread", c.particle_spread)?;
        kwargs.set_item("pef", PyPefConfig { inner: c.pef })?;
        keyword_constructor(slf.get_type().into_any(), kwargs)
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "TrackConfig(search_radius={}, gamma={}, epsilon={}, delta={}, max_iterations={}, polish_step={}, \
             polish_rounds={}, mirror_far_arm={}, passes={}, arm_passes={}, failure_score={}, failure_ratio={}, \
             arm_rhythm={}, cut_rhythm={}, coverage_weight={}, change_window={}, particles={}, particle_layers={}, \
             particle_spread={})",
            c.search_radius,
            c.gamma,
            c.epsilon,
            c.delta,
            c.max_iterations,
            c.polish_step,
            c.polish_rounds,
            if c.mirror_far_arm { "True" } else { "False" },
            c.passes,
            c.arm_passes,
            c.failure_score,
            c.failure_ratio,
            c.arm_rhythm,
            if c.cut_rhythm { "True" } else { "False" },
            c.coverage_weight,
            c.change_window,
            c.particles,
            c.particle_layers,
            c.particle_spread
        )
    }
}
