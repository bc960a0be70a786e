//! `Labeller`: which way round each frame's legs (or arms) are, over a run of frames
//! (`gaitrs_track::identity`).

use gaitrs_track::identity::{LabelConfig, Labeller, Limbs};
use pyo3::prelude::*;

use crate::errors::{guard, invalid};
use crate::number::Real;
use crate::pose::PyPose;

/// Chooses, frame by frame of one run, whether a pose's `limbs` (`"legs"` or `"arms"`) are
/// taken as fitted or with their two sides exchanged: the labelling whose angles run most
/// smoothly and which the image's evidence favours, decided `lag` frames behind the last.
#[pyclass(name = "Labeller", module = "gaitrs")]
pub struct PyLabeller {
    inner: Labeller,
}

#[pymethods]
impl PyLabeller {
    #[new]
    #[pyo3(signature = (limbs, evidence_weight = Real(LabelConfig::default().evidence_weight),
                        jump_weight = Real(LabelConfig::default().jump_weight), lag = LabelConfig::default().lag))]
    fn new(limbs: &str, evidence_weight: Real, jump_weight: Real, lag: usize) -> PyResult<PyLabeller> {
        let limbs = match limbs {
            "legs" => Limbs::Legs,
            "arms" => Limbs::Arms,
            other => return Err(invalid(format!("limbs must be \"legs\" or \"arms\", got {other:?}"))),
        };
        let valid = |w: f64| w.is_finite() && w >= 0.0;
        if !valid(evidence_weight.0) || !valid(jump_weight.0) || lag == 0 {
            return Err(invalid("the labeller's weights must be >= 0 and its lag >= 1".to_string()));
        }
        let config = LabelConfig { evidence_weight: evidence_weight.0, jump_weight: jump_weight.0, lag };
        Ok(PyLabeller { inner: Labeller::new(limbs, config) })
    }

    /// Takes the next frame's pose and `S(limbs exchanged) − S(as fitted)` (0 where unknown).
    #[pyo3(signature = (pose, evidence = Real(0.0)))]
    fn push(&mut self, pose: &PyPose, evidence: Real) -> PyResult<()> {
        if !evidence.0.is_finite() {
            return Err(invalid(format!("the evidence must be a finite number, got {}", evidence.0)));
        }
        guard(|| {
            self.inner.push(&pose.inner, evidence.0);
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
