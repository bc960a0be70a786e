//! Algorithm 1: force-driven refinement of one joint angle (Sec. 5.2, Eq. 10–12).
//!
//! The part below the joint is pulled by its force `F` (Eq. 7) acting at its centroid; the
//! component `F⊥` across the part's image axis turns it about the joint by `Δθ = F⊥ / L`
//! (Eq. 12, L its projected length). Decision (method.md §5): the paper's step 4 applies β
//! twice; we take `θ^{k+1} = θ^k + (γ/(k+1)) Δθ` and stop when a step is smaller than ε, the
//! part's S is below δ or k reaches K, keeping the iterate with the lowest S.

use gaitrs_body::{BodyModel, Joint, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation};
use nalgebra::Vector2;

use crate::config::TrackConfig;
use crate::objective::Objective;

/// What one refinement did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refinement {
    /// The joint's angle kept, degrees.
    pub angle: f64,
    /// The part's S at that angle.
    pub score: f64,
    /// Iterations taken.
    pub iterations: u32,
}

/// Δθ in degrees for a part whose segment angle φ has image axis `axis` (unit, proximal to
/// distal) and projected length `length`, pulled by `force`, for the joint angle that turns
/// it with `segment_sign` (see [`Joint::segment_sign`]), the walker facing `facing_sign`.
///
/// Turning φ forward moves the distal end along `n = s (u_y, −u_x)`, the derivative of the
/// axis `(s sin φ, cos φ)`; `F⊥ = F · n`.
pub fn angle_step(
    force: Vector2<f64>,
    axis: Vector2<f64>,
    length: f64,
    segment_sign: f64,
    facing_sign: f64,
) -> f64 {
    if length <= 1e-9 {
        return 0.0;
    }
    let across = Vector2::new(axis.y, -axis.x) * facing_sign;
    segment_sign * (force.dot(&across) / length).to_degrees()
}

/// Refines `joint` of `pose` by Algorithm 1 within `(min, max)` (its motion range, or a
/// tracked frame's window), `projection` holding `pose` as drawn. On return
/// `pose` holds the best angle found and `projection` is drawn at it; the evaluator's outlines
/// of the parts scored are loaded for it (other parts' outlines are stale).
#[allow(clippy::too_many_arguments)]
pub fn refine_joint(
    joint: Joint,
    (min, max): (f64, f64),
    model: &BodyModel,
    pose: &mut Pose,
    config: &TrackConfig,
    observation: &Observation,
    projection: &mut Projection,
    evaluator: &mut Evaluator,
) -> Refinement {
    let objective = Objective::new(joint, projection);
    let moved = joint.part().subtree();
    evaluator.load_parts(projection, objective.parts);
    let (mut score, mut delta) = objective.evaluate(observation, projection, evaluator);
    let mut best = Refinement { angle: pose.get(joint), score, iterations: 0 };
    for k in 0..config.max_iterations {
        if score < config.delta {
            break;
        }
        let step = config.gamma / f64::from(k + 1) * delta;
        if step.abs() < config.epsilon {
            break;
        }
        pose.set(joint, (pose.get(joint) + step).clamp(min, max));
        projection.redraw(model, pose, moved);
        evaluator.load_parts(projection, objective.parts);
        (score, delta) = objective.evaluate(observation, projection, evaluator);
        best.iterations = k + 1;
        if score < best.score {
            (best.angle, best.score) = (pose.get(joint), score);
        }
    }
    if pose.get(joint) != best.angle {
        pose.set(joint, best.angle);
        projection.redraw(model, pose, moved);
        evaluator.load_parts(projection, objective.parts);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_force_ahead_of_a_hanging_limb_turns_it_forward() {
        let down = Vector2::new(0.0, 1.0);
        // Facing right, forward is +x: a pull to +x across a limb hanging down turns φ up.
        assert!(angle_step(Vector2::new(2.0, 0.0), down, 40.0, 1.0, 1.0) > 0.0);
        assert!(angle_step(Vector2::new(2.0, 0.0), down, 40.0, 1.0, -1.0) < 0.0);
        // For the knee, turning the shank forward is extension: the angle falls.
        assert!(angle_step(Vector2::new(2.0, 0.0), down, 40.0, -1.0, 1.0) < 0.0);
        // Pull along the axis turns nothing; the size is F⊥/L in radians.
        assert_eq!(angle_step(Vector2::new(0.0, 5.0), down, 40.0, 1.0, 1.0), 0.0);
        assert!(
            (angle_step(Vector2::new(4.0, 0.0), down, 40.0, 1.0, 1.0) - 0.1f64.to_degrees()).abs() < 1e-12
        );
    }
}
