//! Frames the tracker could not see whole: the walker partly hidden (a pillar, a panel passing
//! in front), or her silhouette merged with something else (a person crossing behind her). The
//! tracker still fits a pose there, but says so ([`crate::Status::Uncertain`]: it cannot tell
//! these from a fit gone wrong, which it marks alike), and while the silhouette holds more than
//! the walker it predicts her position from her own velocity, not from the silhouette's
//! centroid (Eq. 8), which the other thing drags along.
//!
//! Two signs:
//! - the whole-body S far above what this walker's S usually is (the model drawn over
//!   background where she is hidden: [`SCORE_RATIO`], [`SCORE_FLOOR`]);
//! - a silhouette much larger than the model ([`MERGED`]): S counts the model's pixels off the
//!   silhouette, not the silhouette's off the model, so another thing merged with her does not
//!   raise it.
//!
//! Frames where the silhouette touches the image's side are not judged (the model drawn past
//! the border scores S high however well it fits what is in view). Measured: of the 1,440
//! frames of `benchmarks/track_accuracy.py`'s 24 segmented walkers, where nothing is hidden,
//! one is marked (with the side's frames judged, 19 were), none of the real indoor video's 344
//! frames with a pose; of `benchmarks/recovery.py`'s walks every frame with the walker at least
//! half hidden by the pillar or the panel is marked or has no pose.

use gaitrs_pef::{Observation, Score};

/// A frame is uncertain when its S exceeds this many times the walker's typical S (the median
/// over the last gait cycle, [`crate::Rhythm::typical_score`], of the parts the search fits) ...
pub const SCORE_RATIO: f64 = 3.0;

/// ... and this: the S of a good fit of a whole walker lies under it, whatever her typical S.
pub const SCORE_FLOOR: f64 = 0.1;

/// A silhouette more than this many times the model's area (inside the image) holds something
/// besides the walker. Measured against the last frame's pose: on synthetic walkers the
/// silhouette is at most 1.21 times the model, on the real indoor video (its shadows, the blend
/// of its boundary) at most 1.44; merged with a person crossing behind, 1.5–2.0 while the two
/// overlap by half or more, with the panel 4–5.
pub const MERGED: f64 = 1.6;

/// Whether `observation`'s foreground is more than [`MERGED`] times the area of the body scored
/// by `score` (whole-body, unshifted).
pub fn merged(score: &Score, observation: &Observation) -> bool {
    observation.foreground_area() as f64 > MERGED * score.area as f64
}

/// Whether a frame is uncertain: its S `score` (of the parts the search fits, as the walker's
/// `typical` S is; `None` before there is one: the floor alone then, times [`SCORE_RATIO`]) far
/// above the usual, or `observation`'s silhouette [`merged`] against `body`, the whole body
/// scored.
pub fn uncertain(score: f64, body: &Score, observation: &Observation, typical: Option<f64>) -> bool {
    let limit = typical.map_or(SCORE_RATIO * SCORE_FLOOR, |t| (SCORE_RATIO * t).max(SCORE_FLOOR));
    score > limit || merged(body, observation)
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;

    use super::*;

    /// A whole-body score of `area` model pixels, `outside` of them off the silhouette, S `s`.
    fn score(s: f64, area: u64, outside: u64) -> Score {
        Score {
            score: s,
            boundary_error: 0.0,
            region_error: outside as f64 / area as f64,
            force: Vector2::zeros(),
            boundary_force: Vector2::zeros(),
            region_force: Vector2::zeros(),
            boundary_pixels: 0,
            matched_pixels: 0,
            area,
        }
    }

    fn silhouette(area: usize) -> Observation {
        let (width, height) = (40, 10);
        let mask: Vec<u8> = (0..width * height).map(|i| if i < area { 255 } else { 0 }).collect();
        Observation::new(&mask, &vec![0; width * height], width, height, 10.0).unwrap()
    }

    #[test]
    fn a_silhouette_far_larger_than_the_model_is_merged() {
        let observation = silhouette(200);
        assert!(merged(&score(0.02, 120, 0), &observation) && !merged(&score(0.02, 130, 0), &observation));
        assert!(!merged(&score(0.02, 100, 0), &silhouette(0)));
        assert!(uncertain(0.02, &score(0.02, 120, 0), &observation, Some(0.02)));
        assert!(!uncertain(0.02, &score(0.02, 130, 0), &observation, Some(0.02)));
    }

    #[test]
    fn an_s_far_above_the_walkers_usual_is_uncertain() {
        let observation = silhouette(200);
        let whole = score(0.02, 200, 0);
        let uncertain = |s| uncertain(s, &whole, &observation, Some(0.02));
        assert!(!uncertain(0.09), "under the floor");
        assert!(uncertain(0.11));
        let usual = |s, t| super::uncertain(s, &whole, &observation, t);
        assert!(!usual(0.11, Some(0.05)), "under three times the usual");
        assert!(usual(0.16, Some(0.05)));
        assert!(!usual(0.25, None) && usual(0.31, None));
    }
}
