//! Estimation of the global position, Sec. 5.1: prediction from the foreground centroid,
//! Eq. (8), then an exhaustive search of the window around it.

use gaitrs_body::{BodyModel, Facing, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation, Score};

/// Eq. (8): `X_c = C_c − C_p + X_p`, the position moved as the foreground's centroid moved.
pub fn predict_position(
    previous: (f64, f64),
    centroid_before: (f64, f64),
    centroid_now: (f64, f64),
) -> (f64, f64) {
    (previous.0 + centroid_now.0 - centroid_before.0, previous.1 + centroid_now.1 - centroid_before.1)
}

/// Searches the (2r + 1)² whole-pixel offsets of `pose`'s position for the smallest whole-body
/// S, the joint angles held. The body is projected once, at `pose`, and scored moved by each
/// offset: over r pixels the near and far limbs would move by slightly different amounts
/// under perspective (by r·d/f, about 0.1 px for r = 3 at our default lens), which this
/// neglects. Returns the best pose, projected and loaded into `evaluator`, and its score.
pub fn search_position(
    model: &BodyModel,
    pose: &Pose,
    facing: Facing,
    radius: u32,
    observation: &Observation,
    projection: &mut Projection,
    evaluator: &mut Evaluator,
) -> (Pose, Score) {
    projection.draw(model, pose, facing);
    evaluator.load(projection);
    let r = i64::from(radius);
    let mut best = ((0, 0), evaluator.body(observation, projection, (0, 0)));
    for dy in -r..=r {
        for dx in -r..=r {
            let score = evaluator.body(observation, projection, (dx, dy));
            if score.score < best.1.score {
                best = ((dx, dy), score);
            }
        }
    }
    let ((dx, dy), _) = best;
    let moved = Pose { x: pose.x + dx as f64, y: pose.y + dy as f64, ..*pose };
    projection.draw(model, &moved, facing);
    evaluator.load(projection);
    let score = evaluator.body(observation, projection, (0, 0));
    (moved, score)
}
