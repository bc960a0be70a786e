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
/// a step of `step` degrees, within `(min, max)`, `projection` holding `pose` as drawn. On
/// return `pose` holds the best angle found and `projection` is drawn at it, the objective's
/// outlines loaded. Returns the best S.
#[allow(clippy::too_many_arguments)]
pub fn polish_joint(
    joint: Joint,
    (min, max): (f64, f64),
    model: &BodyModel,
    pose: &mut Pose,
    score: f64,
    (step, rounds): (f64, u32),
    observation: &Observation,
    projection: &mut Projection,
    evaluator: &mut Evaluator,
) -> f64 {
    let objective = Objective::new(joint, projection);
    let moved = joint.part().subtree();
    // A step clamped to the range's end can land on an angle scored already: its S is taken
    // again, not measured again (the same pose scores the same to the bit).
    let mut scored = Scored::default();
    let mut score_at =
        |angle: f64, pose: &mut Pose, projection: &mut Projection, evaluator: &mut Evaluator| {
            let angle = angle.clamp(min, max);
            scored.get_or_score([angle, 0.0], || {
                pose.set(joint, angle);
                projection.redraw(model, pose, moved);
                evaluator.load_parts(projection, objective.parts);
                objective.evaluate(observation, projection, evaluator).0
            })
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
    // Left at the last angle tried: back to the best, drawn and loaded, not scored again.
    let angle = best.0.clamp(min, max);
    if pose.get(joint) != angle {
        pose.set(joint, angle);
        projection.redraw(model, pose, moved);
        evaluator.load_parts(projection, objective.parts);
    }
    best.1
}

/// Polishes a shoulder and its elbow together by a pattern search over both angles, scored by
/// the shoulder's objective (the forearm, mostly): the forearm's place fixes both angles, and
/// polishing them one after the other zig-zags, the shoulder making up for the elbow's error.
/// Each round tries the eight neighbours `h` away in either angle or both, keeps the best and
/// halves `h`. Measured with benchmarks/track_accuracy.py (24 sequences): the near elbow from
/// 5.1° to 4.3°, the near shoulder from 4.0° to 3.5°. Returns the best S.
pub fn polish_arm(
    (shoulder, elbow): (Joint, Joint),
    model: &BodyModel,
    pose: &mut Pose,
    (step, rounds): (f64, u32),
    observation: &Observation,
    (projection, evaluator): (&mut Projection, &mut Evaluator),
) -> f64 {
    let objective = Objective::new(shoulder, projection);
    let moved = shoulder.part().subtree();
    let ((a_min, a_max), (b_min, b_max)) = (shoulder.motion_range(), elbow.motion_range());
    // As in `polish_joint`, a pair of angles clamped onto one scored already is not scored again.
    let mut scored = Scored::default();
    let mut score_at = |(a, b): (f64, f64), pose: &mut Pose| {
        let (a, b) = (a.clamp(a_min, a_max), b.clamp(b_min, b_max));
        scored.get_or_score([a, b], || {
            pose.set(shoulder, a);
            pose.set(elbow, b);
            projection.redraw(model, pose, moved);
            evaluator.load_parts(projection, objective.parts);
            objective.evaluate(observation, projection, evaluator).0
        })
    };
    let start = (pose.get(shoulder), pose.get(elbow));
    let mut best = (start, score_at(start, pose));
    let mut h = step;
    for _ in 0..rounds {
        let centre = best.0;
        for (da, db) in NEIGHBOURS {
            let angles = (centre.0 + da * h, centre.1 + db * h);
            let score = score_at(angles, pose);
            if score < best.1 {
                best = (angles, score);
            }
        }
        h /= 2.0;
    }
    let ((a, b), score) = best;
    let (a, b) = (a.clamp(a_min, a_max), b.clamp(b_min, b_max));
    if (pose.get(shoulder), pose.get(elbow)) != (a, b) {
        pose.set(shoulder, a);
        pose.set(elbow, b);
        projection.redraw(model, pose, moved);
        evaluator.load_parts(projection, objective.parts);
    }
    score
}

/// The S of the angles one polish has scored, by their bits.
#[derive(Debug, Default)]
struct Scored(Vec<([u64; 2], f64)>);

impl Scored {
    /// The S of `angles`: as scored before, else `score()`, kept.
    fn get_or_score(&mut self, angles: [f64; 2], score: impl FnOnce() -> f64) -> f64 {
        let key = angles.map(f64::to_bits);
        if let Some(&(_, s)) = self.0.iter().find(|(k, _)| *k == key) {
            return s;
        }
        let s = score();
        self.0.push((key, s));
        s
    }
}

/// The eight neighbours of a point on a square grid, in steps.
const NEIGHBOURS: [(f64, f64); 8] =
    [(-1.0, -1.0), (-1.0, 0.0), (-1.0, 1.0), (0.0, -1.0), (0.0, 1.0), (1.0, -1.0), (1.0, 0.0), (1.0, 1.0)];

#[cfg(test)]
mod tests {
    use super::*;
    use gaitrs_body::{Camera, Facing};
    use gaitrs_pef::PefConfig;

    #[test]
    fn a_polish_scores_each_angle_once() {
        let (camera, model) = (Camera::new(160, 120).unwrap(), BodyModel::new(100.0, 1.0).unwrap());
        let truth = Projection::render(&model, &Pose::standing(80.0, 60.0), &camera, Facing::Right);
        let observation = Observation::new(&truth.mask(), &truth.edges(), 160, 120, 10.0).unwrap();
        let mut pose = Pose::standing(80.0, 60.0);
        pose.set(Joint::KneeR, 10.0);
        let mut projection = Projection::render(&model, &pose, &camera, Facing::Right);
        let mut evaluator = Evaluator::new(PefConfig::default()).unwrap();
        // A range of one angle: every step of the three rounds is clamped onto it.
        let (range, polish) = ((10.0, 10.0), (2.0, 3));
        let s = polish_joint(
            Joint::KneeR,
            range,
            &model,
            &mut pose,
            1.0,
            polish,
            &observation,
            &mut projection,
            &mut evaluator,
        );
        assert_eq!((evaluator.evaluations(), pose.get(Joint::KneeR)), (1, 10.0));
        let mut fresh = Evaluator::new(PefConfig::default()).unwrap();
        fresh.load(&projection);
        assert_eq!(
            s,
            Objective::new(Joint::KneeR, &projection).evaluate(&observation, &projection, &mut fresh).0
        );
    }
}
