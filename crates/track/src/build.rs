//! The walker's build: the width factor of the body model whose projections, at the poses
//! tracked, overlap the silhouettes best.
//!
//! The stature is the silhouette's height (the Python side takes a median over the first
//! frames, robust to the gait's bobbing); the width cannot be read off a silhouette so simply,
//! since limbs overlap. Least S would do it but is biased thin (the region error counts model
//! pixels outside the silhouette, not silhouette pixels the model leaves uncovered); the ratio
//! of areas is biased fat (overlapping limbs hide model area). The mean intersection over union
//! of model and silhouette penalizes both. Measured on synthetic walkers tracked with width 1
//! (25 frames each, true widths 0.8–1.3, statures 100–240 px): within 0.05 of the truth.

use gaitrs_body::{BodyError, BodyModel, Camera, Facing, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation, PefConfig};

use crate::position::vee;

/// The widths searched: a lean to a broad build.
pub const WIDTH_SEARCH: (f64, f64) = (0.6, 1.6);

/// The grid step of the search; the best is then refined between its neighbours.
const WIDTH_STEP: f64 = 0.02;

/// One frame the width is fitted to: its observation and the pose and facing tracked there.
pub type FittedFrame<'a> = (&'a Observation, Pose, Facing);

/// Mean intersection over union of `model`'s projections at `frames`' poses with their
/// silhouettes, in [0, 1].
pub fn overlap(
    model: &BodyModel,
    camera: &Camera,
    frames: &[FittedFrame<'_>],
    evaluator: &mut Evaluator,
) -> f64 {
    let mut projection = Projection::new(camera);
    let mut sum = 0.0;
    for (observation, pose, facing) in frames {
        projection.draw(model, pose, *facing);
        evaluator.load(&projection);
        let score = evaluator.body(observation, &projection, (0, 0));
        let model_area = score.area as f64;
        let inside = model_area * (1.0 - score.region_error);
        let union = model_area + observation.foreground_area() as f64 - inside;
        sum += if union > 0.0 { inside / union } else { 0.0 };
    }
    sum / frames.len().max(1) as f64
}

/// The width factor in [`WIDTH_SEARCH`] whose model of `stature` overlaps `frames` best
/// ([`overlap`]), `None` without frames.
pub fn fit_width(
    stature: f64,
    camera: &Camera,
    frames: &[FittedFrame<'_>],
    config: PefConfig,
) -> Result<Option<f64>, BodyError> {
    if frames.is_empty() {
        return Ok(None);
    }
    let steps = ((WIDTH_SEARCH.1 - WIDTH_SEARCH.0) / WIDTH_STEP).round() as usize;
    let widths: Vec<f64> = (0..=steps).map(|i| WIDTH_SEARCH.0 + i as f64 * WIDTH_STEP).collect();
    // Each width's overlap on its own: the upper half in a second thread (the tracker waits
    // for the build, and the pipeline's other core for the tracker), the same numbers.
    let (lower, upper) = widths.split_at(widths.len() / 2);
    let overlaps_of = |widths: &[f64]| -> Result<Vec<f64>, BodyError> {
        let mut evaluator = Evaluator::new(config).expect("a validated PEF config");
        widths
            .iter()
            .map(|&width| Ok(overlap(&BodyModel::new(stature, width)?, camera, frames, &mut evaluator)))
            .collect()
    };
    let overlaps = std::thread::scope(|scope| {
        let upper = scope.spawn(|| overlaps_of(upper));
        let mut overlaps = overlaps_of(lower)?;
        overlaps.extend(upper.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))?);
        Ok::<_, BodyError>(overlaps)
    })?;
    let best = (0..widths.len()).max_by(|&a, &b| overlaps[a].total_cmp(&overlaps[b])).expect("widths");
    let offset = match (best.checked_sub(1), overlaps.get(best + 1)) {
        // The V fit looks for a least value: hand it the overlaps' complements.
        (Some(before), Some(after)) => vee(1.0 - overlaps[before], 1.0 - overlaps[best], 1.0 - after),
        _ => 0.0,
    };
    Ok(Some(widths[best] + offset * WIDTH_STEP))
}
