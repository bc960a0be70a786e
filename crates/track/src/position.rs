//! Estimation of the global position, Sec. 5.1: prediction from the foreground centroid,
//! Eq. (8), then a search of the window around it: the paper searches it exhaustively; a
//! descent to the least S finds the same offset (a test) for a third of the evaluations.

use gaitrs_body::{BodyModel, Facing, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation};

/// Eq. (8): `X_c = C_c − C_p + X_p`, the position moved as the foreground's centroid moved.
pub fn predict_position(
    previous: (f64, f64),
    centroid_before: (f64, f64),
    centroid_now: (f64, f64),
) -> (f64, f64) {
    (previous.0 + centroid_now.0 - centroid_before.0, previous.1 + centroid_now.1 - centroid_before.1)
}

/// Searches the whole-pixel offsets of `pose`'s position within `radius` pixels (each axis)
/// for the smallest whole-body S, the joint angles held: from no offset, to the least of the
/// eight neighbours while one is less than the centre (S over position has a single minimum
/// near the truth, Fig. 6; a test holds the descent to the exhaustive search's answer). The
/// body is projected once, at `pose`, and scored moved by each offset: over r pixels the near
/// and far limbs would move by slightly different amounts under perspective (by r·d/f, about
/// 0.1 px for r = 3 at our default lens), which this neglects. Returns the best pose,
/// projected and loaded into `evaluator`.
pub fn search_position(
    model: &BodyModel,
    pose: &Pose,
    facing: Facing,
    radius: u32,
    observation: &Observation,
    projection: &mut Projection,
    evaluator: &mut Evaluator,
) -> Pose {
    projection.draw(model, pose, facing);
    evaluator.load(projection);
    let r = i64::from(radius);
    // Scores by offset, each computed once, within one pixel beyond the radius (for the V).
    let side = 2 * r + 3;
    let mut scores: Vec<Option<f64>> = vec![None; (side * side) as usize];
    let mut score_at = |(dx, dy): (i64, i64)| {
        let slot = &mut scores[((dy + r + 1) * side + dx + r + 1) as usize];
        *slot.get_or_insert_with(|| evaluator.body(observation, projection, (dx, dy)).score)
    };
    let mut best = ((0, 0), score_at((0, 0)));
    loop {
        let centre = best.0;
        for (ox, oy) in NEIGHBOURS {
            let offset = (centre.0 + ox, centre.1 + oy);
            if offset.0.abs() <= r && offset.1.abs() <= r {
                let score = score_at(offset);
                if score < best.1 {
                    best = (offset, score);
                }
            }
        }
        if best.0 == centre {
            break;
        }
    }
    let ((dx, dy), at) = best;
    let fraction_x = vee(score_at((dx - 1, dy)), at, score_at((dx + 1, dy)));
    let fraction_y = vee(score_at((dx, dy - 1)), at, score_at((dx, dy + 1)));
    let moved = Pose { x: pose.x + dx as f64 + fraction_x, y: pose.y + dy as f64 + fraction_y, ..*pose };
    projection.draw(model, &moved, facing);
    evaluator.load(projection);
    moved
}

/// The eight neighbours of a pixel.
const NEIGHBOURS: [(i64, i64); 8] = [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)];

/// The offset, in [−½, ½], of the least value of the V through `(−1, before)`, `(0, at)` and
/// `(1, after)` (two lines of equal and opposite slope): the sub-pixel position of a least S
/// found on whole pixels. S grows about linearly with the distance from its minimum, so a V
/// (equiangular line fit) locates it without the bias a parabola has. Zero when the three do
/// not make a minimum at the middle.
pub fn vee(before: f64, at: f64, after: f64) -> f64 {
    let slope = before.max(after) - at;
    if slope <= 0.0 || at > before || at > after {
        return 0.0;
    }
    (0.5 * (before - after) / slope).clamp(-0.5, 0.5)
}
