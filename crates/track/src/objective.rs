//! What the refinement of one joint angle minimizes: its part's S, or its subtree's for an arm,
//! and the step its force asks for (Sec. 5.2, Eq. 12).

use gaitrs_body::{Joint, LimbClass, PART_COUNT, Part, Projection};
use gaitrs_pef::{Evaluator, Observation};
use nalgebra::Vector2;

use crate::refine::angle_step;

/// The weight of the upper arm's S, relative to its area, in the shoulder's objective.
///
/// The upper arm lies over a torso of the same cloth for much of the cycle, so its own outline
/// is mostly edgeless and its S is least 3–4° from the true shoulder angle (measured on clean
/// frames, every other joint true); where the forearm is shows the shoulder angle better.
/// Measured with benchmarks/track_accuracy.py (24 sequences), near shoulder / elbow error:
/// weight 1: 3.8° / 5.1°; 0.1: 3.4° / 3.9°; 0: 3.1° / 4.6°.
pub const UPPER_ARM_WEIGHT: f64 = 0.1;

/// What Algorithm 1 minimizes for one joint, and how its force turns the joint.
///
/// A leg joint and the elbow are scored by their own part, as the paper does. The shoulder is
/// scored by its subtree, the upper arm with the forearm, their S weighted by their areas and
/// the upper arm's by [`UPPER_ARM_WEIGHT`]. The subtree turns by the torque of its parts'
/// forces, each at its centroid, over twice their moment, `Δθ = Σ w r × F / (2 Σ w |r|²)`,
/// which for one part pulled at the middle of its axis is Eq. (12)'s `F⊥ / L`. Measured with
/// benchmarks/track_accuracy.py: scoring the legs' joints by their subtrees too loses accuracy.
#[derive(Debug, Clone, Copy)]
pub struct Objective {
    joint: Joint,
    /// The parts scored.
    pub parts: &'static [Part],
    weights: [f64; PART_COUNT],
    facing_sign: f64,
}

impl Objective {
    /// The objective of `joint` for the pose `projection` holds.
    pub fn new(joint: Joint, projection: &Projection) -> Objective {
        let part = joint.part();
        let parts = if part.limb_class() == LimbClass::Arm { part.subtree() } else { &part.subtree()[..1] };
        let mut weights = [0.0; PART_COUNT];
        for (weight, &p) in weights.iter_mut().zip(parts) {
            let relative = if p == part && parts.len() > 1 { UPPER_ARM_WEIGHT } else { 1.0 };
            *weight = (projection.part(p).area() as f64 + 1.0) * relative;
        }
        Objective { joint, parts, weights, facing_sign: projection.facing().sign() }
    }

    /// The S at the pose `projection` holds (the parts' outlines loaded) and the step Δθ its
    /// force asks for, degrees.
    pub fn evaluate(
        &self,
        observation: &Observation,
        projection: &Projection,
        evaluator: &mut Evaluator,
    ) -> (f64, f64) {
        let sign = self.joint.segment_sign();
        if let [part] = self.parts {
            let score = evaluator.part(observation, projection, *part, (0, 0));
            let image = projection.part(*part);
            return (
                score.score,
                angle_step(score.force, image.axis(), image.length(), sign, self.facing_sign),
            );
        }
        let pivot = projection.part(self.parts[0]).joint();
        let (mut score, mut total, mut torque, mut moment) = (0.0, 0.0, 0.0, 0.0);
        for (&part, &w) in self.parts.iter().zip(&self.weights) {
            let s = evaluator.part(observation, projection, part, (0, 0));
            let r = projection.part(part).centroid() - pivot;
            score += w * s.score;
            total += w;
            torque += w * s.force.dot(&(Vector2::new(r.y, -r.x) * self.facing_sign));
            moment += w * r.norm_squared();
        }
        let step = if moment > 1e-9 { sign * (torque / (2.0 * moment)).to_degrees() } else { 0.0 };
        (score / total, step)
    }
}
