//! Polishing a joint angle after Algorithm 1: a line search by V fits over shrinking steps.
//!
//! Algorithm 1 stops where its force falls below ε or its steps run out, often a degree or two
//! from the least S of a part, and an error at the hip moves the knee and the foot after it.
//! Each round scores the angle `h` either side of the best so far, takes the least of the three
//! or, where the middle is least, the bottom of the V through them ([`vee`]), and halves `h`.
//! Measured with benchmarks/track_accuracy.py (24 sequences): near hip, knee and ankle errors
//! fall by a third or more. The far arm, mostly hidden, is not polished: its S is flat over
//! much of its swing and the polish lets it wander; it follows the rhythm instead
//! ([`crate::rhythm`]).

use gaitrs_body::{BodyModel, Joint, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation};

use crate::objective::Objective;
use crate::position::vee;

/// Polishes `joint` of `pose` from `score`, its objective's S there, over `rounds` rounds from
/// a step of `step` degrees, `projection` holding `pose` as drawn. On return `pose` holds the
/// best angle found and `projection` is drawn at it, the objective's outlines loaded. Returns
/// the best S.
#[allow(clippy::too_many_arguments)]
pub fn polish_joint(
    joint: Joint,
    model: &BodyModel,
    pose: &mut Pose,
    score: f64,
    (step, rounds): (f64, u32),
    observation: &Observation,
    projection: &mut Projection,
    evaluator: &mut Evaluator,
) -> f64 {
    let (min, max) = joint.motion_range();
    let objective = Objective::new(joint, projection);
    let moved = joint.part().subtree();
    let score_at = |angle: f64, pose: &mut Pose, projection: &mut Projection, evaluator: &mut Evaluator| {
        pose.set(joint, angle.clamp(min, max));
        projection.redraw(model, pose, moved);
        evaluator.load_parts(projection, objective.parts);
        objective.evaluate(observation, projection, evaluator).0
    };
    let mut best = (pose.get(joint), score);
    let mut h = step;
    for _ in 0..rounds {
        let centre = best.0;
        let before = (centre - h, score_at(centre - h, pose, projection, evaluator));
        let after = (centre + h, score_at(centre + h, pose, projection, evaluator));
        let candidate = if before.1 < best.1.min(after.1) {
            before
        } else if after.1 < best.1 {
            after
        } else {
            let angle = centre + h * vee(before.1, best.1, after.1);
            (angle, score_at(angle, pose, projection, evaluator))
        };
        for tried in [before, after, candidate] {
            if tried.1 < best.1 {
                best = tried;
            }
        }
        h /= 2.0;
    }
    if rounds > 0 {
        score_at(best.0, pose, projection, evaluator);
    }
    best.1
}
