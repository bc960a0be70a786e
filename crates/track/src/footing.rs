//! Which foot is the near one, told by where each stands on the floor.
//!
//! Seen from the side, the near foot stands nearer the camera than the far one, so on a floor
//! below the camera its sole meets the image lower down: a few pixels at the distances walkers
//! are filmed from (a hip spacing of 0.1 statures, seen from 5–20 statures). A single frame's
//! fit cannot use it, for the pelvis's height is free in each frame; but the floor is one plane
//! through the whole walk, and the stance foot stands still on it while the other swings. The
//! footprints of one foot lie on one line of the image, those of the other on a line a little
//! above or below it; which is lower tells the labelling of the legs as a whole, where the
//! phase of the gait cycle ([`crate::identity`]) cannot (the cycle half a cycle on, the legs
//! exchanged, reads the same).
//!
//! [`soles`] measures, for a fitted pose, where the silhouette's sole lies under each of the
//! model's feet; [`Floor`] gathers a run's footprints (each frame's foot standing lower in the
//! silhouette, where the model's foot has stood still since the frame before) and fits them
//! with a line, tilted where they spread wide enough, and a step between the near foot's and
//! the far one's ([`Verdict`]). Measured on `benchmarks/foreign_accuracy.py`'s 24 walks, the
//! near foot's footprints as the truth labels them stand 0.3–3.8 px below the far one's in every
//! walk on the true masks (t from 2.5 to 13) and in 22 of the 24 from video (docs/accuracy.md).

use gaitrs_body::{Facing, Landmarks, SideLandmarks};
use gaitrs_pef::Observation;

/// One foot of a fitted pose on the image: the columns its sole spans (heel to toe), the model
/// sole's lowest row, and the silhouette's sole row under it (the lowest row whose foreground
/// covers at least half those columns; `None` where there is none, or the foot is out of view).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sole {
    /// The sole's first and last image column.
    pub columns: (f64, f64),
    /// The model sole's lowest image row.
    pub model_row: f64,
    /// The silhouette's sole row under the model's foot.
    pub image_row: Option<f64>,
}

impl Sole {
    /// The sole's middle column.
    pub fn centre(&self) -> f64 {
        0.5 * (self.columns.0 + self.columns.1)
    }
}

/// The left and right [`Sole`] of the pose whose `landmarks` are given, on `observation`.
pub fn soles(observation: &Observation, landmarks: &Landmarks) -> [Sole; 2] {
    [landmarks.left, landmarks.right].map(|side| sole(observation, &side))
}

fn sole(observation: &Observation, side: &SideLandmarks) -> Sole {
    let columns = (side.heel.x.min(side.toe.x), side.heel.x.max(side.toe.x));
    let model_row = side.heel.y.max(side.toe.y);
    let (x0, x1) = (columns.0.floor(), columns.1.ceil());
    let inside = x0 >= 1.0 && x1 <= observation.width() as f64 - 2.0;
    let image_row = observation.foreground_rows().filter(|_| inside).and_then(|(top, bottom)| {
        let (x0, x1) = (x0 as usize, x1 as usize);
        let half = (x1 - x0 + 1).div_ceil(2) as u64;
        (top..=bottom).rev().find(|&y| observation.foreground_in_run(y, x0, x1).0 >= half).map(|y| y as f64)
    });
    Sole { columns, model_row, image_row }
}

/// The constants of [`Floor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorConfig {
    /// Pixels a foot may move from one frame to the next and still be standing.
    pub still: f64,
    /// Footprints of each foot a verdict needs.
    pub least: usize,
    /// How many foot lengths the footprints must spread over before the floor's tilt is
    /// fitted (a camera rolled a degree tilts it by more than the near and far feet differ).
    pub tilt_span: f64,
    /// The least scatter (px) the footprints are taken to have about the floor: the sole rows
    /// are whole pixels, and a few footprints on one row would otherwise say too much.
    pub least_scatter: f64,
}

impl Default for FloorConfig {
    fn default() -> FloorConfig {
        FloorConfig { still: 1.5, least: 3, tilt_span: 2.0, least_scatter: 0.5 }
    }
}

/// A footprint: a foot standing on the floor in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Footprint {
    /// The sole's middle column.
    x: f64,
    /// The silhouette's sole row.
    row: f64,
    /// Whether the foot is the near one, as the legs are labelled.
    near: bool,
    /// The sole's length in columns.
    length: f64,
}

/// What a run's footprints say of its labelling: how many pixels the near foot's footprints
/// stand below the far one's (`lower`; positive as the camera sees a walker, nearer feet lower),
/// and that over its standard error (`t`, the footprints of one stance counted as one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Pixels the near foot's footprints stand below the far one's.
    pub lower: f64,
    /// `lower` over its standard error.
    pub t: f64,
}

/// The footprints of one run of frames.
#[derive(Debug, Clone, Default)]
pub struct Floor {
    config: FloorConfig,
    footprints: Vec<Footprint>,
    /// The frame before's two feet's middle columns.
    before: Option<[f64; 2]>,
}

impl Floor {
    /// A floor with no footprints yet.
    pub fn new(config: FloorConfig) -> Floor {
        Floor { config, ..Floor::default() }
    }

    /// Forgets the run: the next frame starts another.
    pub fn reset(&mut self) {
        *self = Floor::new(self.config);
    }

    /// Takes the next frame's [`soles`] (left, right) of its pose, facing `facing` (the near
    /// side the right facing image right, method.md §7); `None` where the frame has no pose
    /// (the next one then starts afresh).
    pub fn push(&mut self, soles: Option<&[Sole; 2]>, facing: Facing) {
        let Some(soles) = soles else {
            self.before = None;
            return;
        };
        let before = self.before.replace(soles.map(|s| s.centre()));
        let (Some(left), Some(right), Some(before)) = (soles[0].image_row, soles[1].image_row, before) else {
            return;
        };
        let stance = usize::from(right > left);
        let foot = soles[stance];
        let moved = before.iter().map(|b| (foot.centre() - b).abs()).fold(f64::INFINITY, f64::min);
        if moved <= self.config.still {
            let near = stance == usize::from(facing == Facing::Right);
            let row = if stance == 0 { left } else { right };
            self.footprints.push(Footprint {
                x: foot.centre(),
                row,
                near,
                length: foot.columns.1 - foot.columns.0,
            });
        }
    }

    /// The footprints' verdict: the rows fitted by least squares with a line (level until they
    /// spread over [`FloorConfig::tilt_span`] foot lengths) and a step for the near foot, then
    /// again without those more than three robust deviations off; `None` until each foot has
    /// [`FloorConfig::least`] footprints.
    pub fn verdict(&self) -> Option<Verdict> {
        let near = self.footprints.iter().filter(|f| f.near).count();
        if near.min(self.footprints.len() - near) < self.config.least {
            return None;
        }
        let (lo, hi) = self
            .footprints
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), f| (lo.min(f.x), hi.max(f.x)));
        let length = self.footprints.iter().map(|f| f.length).sum::<f64>() / self.footprints.len() as f64;
        let tilted = hi - lo > self.config.tilt_span * length;
        let first = fit(&self.footprints, tilted)?;
        let mut deviations: Vec<f64> = self.footprints.iter().map(|f| (f.row - first.at(f)).abs()).collect();
        deviations.sort_by(f64::total_cmp);
        let spread = 1.4826 * deviations[deviations.len() / 2] + 0.3;
        let kept: Vec<Footprint> =
            self.footprints.iter().copied().filter(|f| (f.row - first.at(f)).abs() < 3.0 * spread).collect();
        let line = fit(&kept, tilted)?;
        let dof = kept.len() as f64 - if tilted { 3.0 } else { 2.0 };
        let residual: f64 = kept.iter().map(|f| (f.row - line.at(f)).powi(2)).sum();
        let scatter = (residual / dof).max(self.config.least_scatter.powi(2));
        // a foot's footprints over one stance share its placement and the segmentation's error
        // there: the error counts once a step, not once a frame
        let steps = 1 + kept.windows(2).filter(|pair| pair[0].near != pair[1].near).count();
        let se = (scatter * line.step_variance * kept.len() as f64 / steps as f64).sqrt();
        Some(Verdict { lower: line.step, t: line.step / se })
    }
}

/// The rows fitted: `row = a + b · (x − x̄) + step · near`, with the step's variance per unit
/// of the rows' scatter.
#[derive(Debug, Clone, Copy)]
struct Fitted {
    a: f64,
    b: f64,
    mean_x: f64,
    step: f64,
    step_variance: f64,
}

impl Fitted {
    fn at(&self, f: &Footprint) -> f64 {
        self.a + self.b * (f.x - self.mean_x) + if f.near { self.step } else { 0.0 }
    }
}

/// The least-squares [`Fitted`] of `footprints` (level unless `tilted`), `None` where they do
/// not hold footprints of both feet (or the normal equations are singular).
fn fit(footprints: &[Footprint], tilted: bool) -> Option<Fitted> {
    let n = footprints.len() as f64;
    let mean_x = footprints.iter().map(|f| f.x).sum::<f64>() / n;
    let columns = |f: &Footprint| {
        nalgebra::Vector3::new(1.0, if tilted { f.x - mean_x } else { 0.0 }, f64::from(u8::from(f.near)))
    };
    let mut normal = nalgebra::Matrix3::zeros();
    let mut moment = nalgebra::Vector3::zeros();
    for f in footprints {
        let c = columns(f);
        normal += c * c.transpose();
        moment += c * f.row;
    }
    if !tilted {
        normal[(1, 1)] = 1.0; // the tilt held at zero
    }
    let inverse = normal.try_inverse()?;
    let [a, b, step] = (inverse * moment).into();
    (inverse[(2, 2)].is_finite() && inverse[(2, 2)] > 0.0).then_some(Fitted {
        a,
        b,
        mean_x,
        step,
        step_variance: inverse[(2, 2)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sole over columns `x ± 8`, the silhouette's at `row`.
    fn foot(x: f64, row: f64) -> Sole {
        Sole { columns: (x - 8.0, x + 8.0), model_row: row, image_row: Some(row) }
    }

    /// A walk facing image right of `steps` steps of 12 frames each, feet alternating (the
    /// right one down first), the right foot's footprints `near_lower` px below the left's, on
    /// a floor tilted by `tilt` px a column, rows rounded as a mask gives them; each frame's
    /// soles (left, right).
    fn walk(steps: usize, near_lower: f64, tilt: f64) -> Vec<[Sole; 2]> {
        let mut frames = vec![];
        for step in 0..steps {
            let x = 100.0 + 40.0 * step as f64;
            let right = step % 2 == 0;
            let floor = 300.0 + tilt * x + if right { near_lower / 2.0 } else { -near_lower / 2.0 };
            for frame in 0..12 {
                let swing = foot(x - 40.0 + 7.0 * frame as f64, (floor - 10.0).round());
                let stance = foot(x, floor.round());
                frames.push(if right { [swing, stance] } else { [stance, swing] });
            }
        }
        frames
    }

    fn verdict(frames: &[[Sole; 2]], facing: Facing) -> Option<Verdict> {
        let mut floor = Floor::new(FloorConfig::default());
        for soles in frames {
            floor.push(Some(soles), facing);
        }
        floor.verdict()
    }

    #[test]
    fn the_foot_standing_lower_is_the_near_one() {
        // the right foot 2 px lower: facing right (the right side near) the labelling is right,
        // facing left the wrong way round
        let right = verdict(&walk(6, 2.0, 0.0), Facing::Right).unwrap();
        assert!((right.lower - 2.0).abs() < 0.1 && right.t > 3.0, "{right:?}");
        let left = verdict(&walk(6, 2.0, 0.0), Facing::Left).unwrap();
        assert!((left.lower + 2.0).abs() < 0.1 && left.t < -3.0, "{left:?}");
    }

    #[test]
    fn a_tilted_floor_is_not_taken_for_depth() {
        // rolled a degree: the floor 0.0175 px lower a column, 3.5 px over the walk, more than
        // the feet differ by; the footprints still say which foot is the near one
        let tilted = verdict(&walk(6, 1.0, 0.0175), Facing::Right).unwrap();
        assert!((tilted.lower - 1.0).abs() < 0.3 && tilted.t > 2.0, "{tilted:?}");
        // the same tilt with no depth says nothing either way
        let level = verdict(&walk(6, 0.0, 0.0175), Facing::Right).unwrap();
        assert!(level.lower.abs() < 0.5 && level.t.abs() < 2.0, "{level:?}");
    }

    #[test]
    fn a_verdict_needs_footprints_of_both_feet_standing_still() {
        let frames = walk(6, 2.0, 0.0);
        assert_eq!(verdict(&frames[..12], Facing::Right), None); // one foot only
        assert!(verdict(&frames[..36], Facing::Right).is_some());
        // a lower foot sliding 3 px a frame never stands
        let sliding: Vec<[Sole; 2]> =
            (0..40).map(|i| [foot(3.0 * i as f64, 300.0), foot(200.0, 290.0)]).collect();
        let mut floor = Floor::new(FloorConfig::default());
        for soles in &sliding {
            floor.push(Some(soles), Facing::Right);
        }
        assert!(floor.footprints.is_empty());
        // nor does a foot unseen, nor a frame after one without a pose
        let unseen = Sole { image_row: None, ..foot(10.0, 300.0) };
        floor.push(Some(&[unseen, foot(50.0, 290.0)]), Facing::Right);
        floor.push(None, Facing::Right);
        floor.push(Some(&[foot(10.0, 300.0), foot(50.0, 290.0)]), Facing::Right);
        assert!(floor.footprints.is_empty());
    }

    #[test]
    fn a_sole_is_read_where_the_silhouette_covers_half_its_columns() {
        // a shoe over columns 40..=59 whose sole is at row 70, a toe of 4 columns one row lower
        // (less than half the columns: not the sole), and a leg above it
        let (width, height) = (100, 80);
        let mut mask = vec![0u8; width * height];
        for y in 20..=70 {
            for x in 40..=59 {
                mask[y * width + x] = 255;
            }
        }
        for x in 56..=59 {
            mask[71 * width + x] = 255;
        }
        let observation = Observation::new(&mask, &vec![0; width * height], width, height, 10.0).unwrap();
        let mut side = SideLandmarks::default();
        (side.heel, side.toe) = (nalgebra::Point2::new(40.2, 69.0), nalgebra::Point2::new(59.4, 70.5));
        let read = sole(&observation, &side);
        assert_eq!(read.image_row, Some(70.0));
        assert_eq!((read.columns, read.model_row), ((40.2, 59.4), 70.5));
        // a foot at the image's side is not read
        (side.heel, side.toe) = (nalgebra::Point2::new(0.4, 69.0), nalgebra::Point2::new(18.0, 70.5));
        assert_eq!(sole(&observation, &side).image_row, None);
    }
}
