//! `Tracker`: the hierarchical search frame by frame, from Python.

use gaitrs_body::{BodyModel, Camera, Facing, JOINT_COUNT, Pose, STATURE_RANGE};
use gaitrs_pef::Observation;
use gaitrs_track::{History, Rhythm, Status, Step, TrackConfig, Tracker};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::config::PyTrackConfig;
use crate::errors::{body_error, detach, guard, invalid, pef_error};
use crate::evaluate::PyObservation;
use crate::footing::{SoleTuple, sole_tuple};
use crate::image::Image;
use crate::model::{PyBodyModel, PyCamera};
use crate::number::{Int, Real};
use crate::pose::PyPose;

/// A pickled tracker's history: pose, pose before, as `[x, y, ten angles]`, and the foreground
/// centroid.
type PickledHistory = (Vec<f64>, Option<Vec<f64>>, (f64, f64));

/// A pickled tracker's state: last status, score, facing, history and the rhythm's frames
/// (`[x, y, ten angles, S]` each).
type State = (String, Option<f64>, Option<i64>, Option<PickledHistory>, Vec<Vec<f64>>);

/// [`State`] as `__setstate__` takes it: any Python numbers, checked after.
type StateIn =
    (String, Option<Real>, Option<Int>, Option<(Vec<Real>, Option<Vec<Real>>, (Real, Real))>, Vec<Vec<Real>>);

/// Python numbers as `f64`s.
fn reals(values: Vec<Real>) -> Vec<f64> {
    values.into_iter().map(|Real(v)| v).collect()
}

/// A pose as `[x, y, ten angles]`.
fn to_fields(pose: &Pose) -> Vec<f64> {
    [pose.x, pose.y].into_iter().chain(pose.angles).collect()
}

/// A pose from `[x, y, ten angles]`, validated.
fn from_fields(fields: &[f64]) -> PyResult<Pose> {
    let angles = <[f64; JOINT_COUNT]>::try_from(fields.get(2..).unwrap_or_default())
        .map_err(|_| invalid(format!("a pickled pose has 12 numbers, got {}", fields.len())))?;
    Ok(PyPose::checked(Pose { x: fields[0], y: fields[1], angles })?.inner)
}

/// The status names, as Python sees them.
const STATUSES: [&str; 7] =
    ["not started", "tracked", "started", "initialized", "recovered", "uncertain", "no person"];

/// Tracks one walker through frames of (mask, edges), uint8 `H × W` each.
///
/// `key_poses` are the six poses to initialize from (rows of ten angles in the contract's
/// order; `gaitrs.key_poses.as_array()`). Without `model`, the stature is taken from the first
/// frame's silhouette height; without `camera`, a default camera for the frame's size.
#[pyclass(name = "_Tracker", module = "gaitrs._native")]
pub struct PyTracker {
    key_poses: Vec<[f64; JOINT_COUNT]>,
    config: TrackConfig,
    model: Option<BodyModel>,
    camera: Option<Camera>,
    tracker: Option<Tracker>,
    /// The last frame's observation, whose memory the next frame's reuses.
    observation: Option<Observation>,
    status: &'static str,
    score: Option<f64>,
}

#[pymethods]
impl PyTracker {
    #[new]
    #[pyo3(signature = (key_poses, model = None, camera = None, config = None))]
    fn new(
        key_poses: Vec<Vec<f64>>,
        model: Option<&PyBodyModel>,
        camera: Option<&PyCamera>,
        config: Option<&PyTrackConfig>,
    ) -> PyResult<Self> {
        let key_poses = key_poses
            .into_iter()
            .map(|row| {
                <[f64; JOINT_COUNT]>::try_from(row.as_slice())
                    .map_err(|_| invalid(format!("a key pose has ten angles, got {}", row.len())))
            })
            .collect::<PyResult<Vec<_>>>()?;
        if key_poses.is_empty() {
            return Err(invalid("at least one key pose is needed".to_string()));
        }
        Ok(PyTracker {
            key_poses,
            config: config.map_or_else(TrackConfig::default, |c| c.inner),
            model: model.map(|m| m.inner.clone()),
            camera: camera.map(|c| c.inner),
            tracker: None,
            observation: None,
            status: "not started",
            score: None,
        })
    }

    /// Tracks one frame; returns its `Pose`, or `None` when no person is seen (before the first
    /// pose without a model given, also while the silhouette is too short for any body model,
    /// under `STATURE_RANGE[0]` rows). An `InternalError` (a bug) leaves the tracker to start
    /// afresh on the next frame.
    fn step(
        &mut self,
        py: Python<'_>,
        mask: &Bound<'_, PyAny>,
        edges: &Bound<'_, PyAny>,
    ) -> PyResult<Option<PyPose>> {
        let (mask, edges) = (Image::extract("mask", mask)?, Image::extract("edges", edges)?);
        let (shape, other) = (mask.shape(), edges.shape());
        if shape != other {
            return Err(invalid(format!("mask is {shape:?} (height, width) but edges is {other:?}")));
        }
        let (height, width) = shape;
        let camera = self.camera_for(width, height)?;
        let (mask, edges) = (mask.pixels().into_owned(), edges.pixels().into_owned());
        let (tracker, key_poses, model, config, reused) =
            (&mut self.tracker, &self.key_poses, &mut self.model, self.config, &mut self.observation);
        let result = detach(py, move || -> Result<_, String> {
            let built = match reused {
                Some(observation) => observation.update(&mask, &edges, width, height, config.pef.mu),
                None => {
                    Observation::new(&mask, &edges, width, height, config.pef.mu).map(|o| *reused = Some(o))
                }
            };
            built.map_err(|e| pef_error(e).to_string())?;
            let observation = reused.as_ref().expect("built above");
            advance(tracker, key_poses, model, config, &camera, observation)
        });
        self.finish(result)
    }

    /// `step` on a frame already made an `Observation` (with this tracker's PEF constants), not
    /// making it again: `fit_build` also fits the build to it.
    fn step_observation(&mut self, py: Python<'_>, observation: &PyObservation) -> PyResult<Option<PyPose>> {
        if observation.config != self.config.pef {
            return Err(invalid("the observation's PEF constants are not the tracker's".to_string()));
        }
        let camera = self.camera_for(observation.inner.width(), observation.inner.height())?;
        let (tracker, key_poses, model, config) =
            (&mut self.tracker, &self.key_poses, &mut self.model, self.config);
        let observation = &observation.inner;
        let result = detach(py, move || advance(tracker, key_poses, model, config, &camera, observation));
        self.finish(result)
    }

    /// How the last frame went: "tracked", "initialized", "recovered", "uncertain", "no person"
    /// (or "not started").
    #[getter]
    fn status(&self) -> &'static str {
        self.status
    }

    /// How many times the PEF has scored a part or the whole body so far.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.tracker.as_ref().map_or(0, Tracker::evaluations)
    }

    /// The last frame's whole-body S, `None` without a pose.
    #[getter]
    fn score(&self) -> Option<f64> {
        self.score
    }

    /// The body model in use (`None` before the first frame when it is estimated).
    #[getter]
    fn model(&self) -> Option<PyBodyModel> {
        self.model.clone().map(|inner| PyBodyModel { inner })
    }

    /// The last frame's evidence of its limbs' identity: how much its whole-body S rises with
    /// the legs, and with the arms, exchanged side for side (`None` without a pose).
    #[getter]
    fn evidence(&self) -> Option<(f64, f64)> {
        self.tracker
            .as_ref()
            .filter(|_| self.score.is_some())
            .and_then(Tracker::evidence)
            .map(|[legs, arms]| (legs, arms))
    }

    /// The last pose's left and right feet on the image, each `(first column, last column,
    /// model sole's lowest row, silhouette's sole row or None)`, heel to toe (`None` without a
    /// pose): what tells over a run which foot is the near one (`Labeller.push`).
    #[getter]
    fn soles(&self) -> Option<[SoleTuple; 2]> {
        self.tracker
            .as_ref()
            .filter(|_| self.score.is_some())
            .and_then(Tracker::soles)
            .map(|soles| soles.map(sole_tuple))
    }

    /// The walker's facing: +1 image right, -1 image left (`None` before a pose).
    #[getter]
    fn direction(&self) -> Option<i64> {
        self.tracker.as_ref().filter(|_| self.score.is_some()).map(|t| t.facing().direction())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>, State)> {
        let this = slf.borrow();
        let key_poses: Vec<Vec<f64>> = this.key_poses.iter().map(|row| row.to_vec()).collect();
        let model = this.model.clone().map(|inner| PyBodyModel { inner });
        let camera = this.camera.map(|inner| PyCamera { inner });
        let config = PyTrackConfig { inner: this.config };
        let args = (key_poses, model, camera, config).into_pyobject(slf.py())?;
        let (facing, history, rhythm) = match this.tracker.as_ref().map(Tracker::state) {
            Some((facing, history, rhythm)) => {
                let frames = rhythm.frames().map(|(pose, score)| {
                    let mut fields = to_fields(pose);
                    fields.push(score);
                    fields
                });
                (Some(facing.direction()), history, frames.collect())
            }
            None => (None, None, Vec::new()),
        };
        let history = history.map(|h| (to_fields(&h.pose), h.before.as_ref().map(to_fields), h.centroid));
        let state = (this.status.to_string(), this.score, facing, history, rhythm);
        Ok((slf.get_type().into_any(), args, state))
    }

    fn __setstate__(&mut self, state: StateIn) -> PyResult<()> {
        let (status, score, facing, history, rhythm) = state;
        let (score, facing) = (score.map(|Real(s)| s), facing.map(|Int(d)| d));
        let history = history.map(|(pose, before, (x, y))| (reals(pose), before.map(reals), (x.0, y.0)));
        let rhythm: Vec<Vec<f64>> = rhythm.into_iter().map(reals).collect();
        let status = STATUSES
            .into_iter()
            .find(|known| *known == status)
            .ok_or_else(|| invalid(format!("unknown tracker status {status:?}")))?;
        if let Some(score) = score.filter(|s| !s.is_finite()) {
            return Err(invalid(format!("a pickled tracker's score must be finite, got {score}")));
        }
        let mut restored = None;
        if let (Some(direction), Some(model), Some(camera)) = (facing, self.model.clone(), self.camera) {
            let facing = Facing::from_direction(direction).map_err(body_error)?;
            let history = history
                .map(|(pose, before, centroid)| -> PyResult<History> {
                    if !(centroid.0.is_finite() && centroid.1.is_finite()) {
                        return Err(invalid(format!("a pickled centroid must be finite, got {centroid:?}")));
                    }
                    let before = before.as_deref().map(from_fields).transpose()?;
                    Ok(History { pose: from_fields(&pose)?, before, centroid })
                })
                .transpose()?;
            let mut tracker = guard(|| {
                Tracker::new(model, &camera, self.config, self.key_poses.clone())
                    .map_err(|e| invalid(e.to_string()))
            })?;
            let frames = rhythm
                .iter()
                .map(|fields| match fields.split_last() {
                    Some((&score, pose)) if score.is_finite() => Ok((from_fields(pose)?, score)),
                    _ => Err(invalid("a pickled rhythm frame is [x, y, ten angles, S]".to_string())),
                })
                .collect::<PyResult<Vec<_>>>()?;
            guard(|| {
                tracker.restore(facing, history, Rhythm::from_frames(facing, frames));
                Ok(())
            })?;
            restored = Some(tracker);
        }
        // All checked: only now is the state replaced, so a refused one leaves the tracker as it was.
        (self.status, self.score) = (status, score);
        if restored.is_some() {
            self.tracker = restored;
        }
        Ok(())
    }
}

impl PyTracker {
    /// The camera for frames of `width × height`: the one given (which must be of that size),
    /// else a default one, kept for the next frames.
    fn camera_for(&mut self, width: usize, height: usize) -> PyResult<Camera> {
        let camera = match self.camera {
            Some(camera) if (camera.width(), camera.height()) != (width, height) => {
                let camera = (camera.width(), camera.height());
                return Err(invalid(format!(
                    "the frame is {:?} (width, height) but the camera's is {camera:?}",
                    (width, height)
                )));
            }
            Some(camera) => camera,
            None => Camera::new(width, height).map_err(body_error)?,
        };
        self.camera = Some(camera);
        Ok(camera)
    }

    /// The status, score and pose of a frame [`advance`]d (with the GIL released).
    fn finish(&mut self, result: PyResult<Result<Option<Step>, String>>) -> PyResult<Option<PyPose>> {
        let step = match result {
            Ok(step) => step.map_err(invalid)?,
            Err(panicked) => {
                // The tracker may be half-way through a frame: start afresh on the next one.
                (self.tracker, self.status, self.score) = (None, "not started", None);
                return Err(panicked);
            }
        };
        let Some(step) = step else {
            (self.status, self.score) = ("no person", None);
            return Ok(None);
        };
        self.status = match step.status {
            Status::Tracked => "tracked",
            Status::Started => "started",
            Status::Initialized => "initialized",
            Status::Recovered => "recovered",
            Status::Uncertain => "uncertain",
            Status::NoPerson => "no person",
        };
        self.score = step.score;
        step.pose.map(PyPose::checked).transpose()
    }
}

/// Tracks `observation`, first making the tracker (and, without one given, the body model from
/// the silhouette's height) if there is none yet; `None` while the silhouette is too short for
/// any body model.
fn advance(
    tracker: &mut Option<Tracker>,
    key_poses: &[[f64; JOINT_COUNT]],
    model: &mut Option<BodyModel>,
    config: TrackConfig,
    camera: &Camera,
    observation: &Observation,
) -> Result<Option<Step>, String> {
    if tracker.is_none() {
        let Some((top, bottom)) = observation.foreground_rows() else { return Ok(None) };
        let height = (bottom - top + 1) as f64;
        if model.is_none() && height < STATURE_RANGE.0 {
            return Ok(None); // too short for any body model: no person yet
        }
        if model.is_none() {
            *model = Some(BodyModel::new(height, 1.0).map_err(|e| e.to_string())?);
        }
        let model = model.clone().expect("set above");
        *tracker = Some(Tracker::new(model, camera, config, key_poses.to_vec()).map_err(|e| e.to_string())?);
    }
    Ok(Some(tracker.as_mut().expect("set above").step(observation)))
}
