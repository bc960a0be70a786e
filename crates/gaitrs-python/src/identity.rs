//! `Labeller`: which way round each frame's legs are, over a run of frames, read against a gait
//! cycle (`gaitrs_track::identity`).

use gaitrs_track::identity::{GaitPrior, LabelConfig, Labeller};
use pyo3::prelude::*;

use crate::errors::{guard, invalid};
use crate::number::Real;
use crate::pose::PyPose;

/// Chooses, frame by frame of one run, whether a pose's legs are taken as fitted or with their
/// two sides exchanged: the labelling whose hip and knee angles follow the gait cycle `prior`
/// (rows of `(hip_l, knee_l, hip_r, knee_r)` at evenly spaced phases, at least 8) with a phase
/// advancing steadily, and which the image's evidence favours; decided `lag` frames behind the
/// last.
#[pyclass(name = "Labeller", module = "gaitrs")]
pub struct PyLabeller {
    inner: Labeller,
}

#[pymethods]
impl PyLabeller {
    #[new]
    #[pyo3(signature = (prior, evidence_weight = Real(LabelConfig::default().evidence_weight),
                        observation_weight = Real(LabelConfig::default().observation_weight),
                        flip_cost = Real(LabelConfig::default().flip_cost), lag = LabelConfig::default().lag))]
    fn new(
        prior: Vec<[f64; 4]>,
        evidence_weight: Real,
        observation_weight: Real,
        flip_cost: Real,
        lag: usize,
    ) -> PyResult<PyLabeller> {
        let prior = GaitPrior::new(prior).ok_or_else(|| {
            invalid("the gait prior must hold at least 8 phases of finite angles".to_string())
        })?;
        let valid = |w: f64| w.is_finite() && w >= 0.0;
        if !valid(evidence_weight.0) || !valid(observation_weight.0) || !valid(flip_cost.0) || lag == 0 {
            return Err(invalid(
                "the labeller's weights must be finite and >= 0 and its lag >= 1".to_string(),
            ));
        }
        let config = LabelConfig {
            evidence_weight: evidence_weight.0,
            observation_weight: observation_weight.0,
            flip_cost: flip_cost.0,
            lag,
            ..LabelConfig::default()
        };
        Ok(PyLabeller { inner: Labeller::new(prior, config) })
    }

    /// Takes the next frame's pose, `S(legs exchanged) − S(as fitted)` (0 where unknown) and
    /// which way the walker travels through the cycle: True forward (moving the way she faces),
    /// False backward, None where her motion does not say.
    #[pyo3(signature = (pose, evidence = Real(0.0), travel = None))]
    fn push(&mut self, pose: &PyPose, evidence: Real, travel: Option<bool>) -> PyResult<()> {
        if !evidence.0.is_finite() {
            return Err(invalid(format!("the evidence must be a finite number, got {}", evidence.0)));
        }
        guard(|| {
            self.inner.push(&pose.inner, evidence.0, travel);
            Ok(())
        })
    }

    /// The labellings decided since the last call, in frame order (True = exchanged).
    fn decided(&mut self) -> Vec<bool> {
        self.inner.decided()
    }

    /// At the run's end: every labelling not yet decided, in order; the labeller is then empty.
    fn finish(&mut self) -> PyResult<Vec<bool>> {
        guard(|| Ok(self.inner.finish()))
    }
}
