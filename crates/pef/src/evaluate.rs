//! The pose evaluation function, Eq. (6)–(7): boundary and region matching combined, for each
//! part and for the whole body.

use std::sync::atomic::{AtomicU64, Ordering};

use gaitrs_body::{Outlines, PART_COUNT, Part, Projection};
use nalgebra::Vector2;

use crate::boundary::{BoundaryMatch, Springs};
use crate::config::PefConfig;
use crate::error::PefError;
use crate::observation::Observation;
use crate::region::{RegionMatch, union_runs};

/// Every part's bit in [`Evaluator`]'s `stale`.
const ALL_PARTS: u16 = (1 << PART_COUNT) - 1;

/// `part`'s bit in [`Evaluator`]'s `stale`.
const fn bit(part: Part) -> u16 {
    1 << part.index()
}

/// The PEF of a part or of the whole body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// `S = (1 − α) E_b / μ + α E_r`, in [0, 1]: 0 is a perfect match.
    pub score: f64,
    /// `E_b`, Eq. (2), in pixels, in [0, μ].
    pub boundary_error: f64,
    /// `E_r`, Eq. (5), in [0, 1].
    pub region_error: f64,
    /// `F = (1 − α) F_b + α F_r`, pixels, image axes.
    pub force: Vector2<f64>,
    /// `F_b`, Eq. (4).
    pub boundary_force: Vector2<f64>,
    /// `F_r = c1 − c2`.
    pub region_force: Vector2<f64>,
    /// Visible boundary pixels `c`.
    pub boundary_pixels: usize,
    /// How many of them found an edge within μ.
    pub matched_pixels: usize,
    /// Region pixels inside the image, `|P1| + |P2|`.
    pub area: u64,
}

impl Score {
    /// Combines the two matches with weight `alpha` on the region. `S` is kept to [0, 1]: a
    /// weighted mean of two numbers in it can round a little past 1 (found by `tests/fuzz.rs`).
    pub fn combine(boundary: &BoundaryMatch, region: &RegionMatch, alpha: f64, config: &PefConfig) -> Score {
        let (boundary_error, region_error) = (boundary.error(config), region.error());
        let (boundary_force, region_force) = (boundary.force(), region.force());
        Score {
            score: ((1.0 - alpha) * boundary_error / config.mu + alpha * region_error).clamp(0.0, 1.0),
            boundary_error,
            region_error,
            force: boundary_force * (1.0 - alpha) + region_force * alpha,
            boundary_force,
            region_force,
            boundary_pixels: boundary.pixels,
            matched_pixels: boundary.matched,
            area: region.area,
        }
    }
}

/// The PEF of a whole pose: the body's and each part's.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The whole body, with α for the body.
    pub body: Score,
    /// Each part, indexed by [`Part::index`], with its limb class's α.
    pub parts: [Score; PART_COUNT],
}

/// Evaluates projections of the body against an observation, holding the visible outlines of
/// the projection last loaded (taken as first read) so that it can be scored many times (shifted, for the global
/// position search) without projecting it again.
#[derive(Debug)]
pub struct Evaluator {
    config: PefConfig,
    /// The springs of `config`.
    springs: Springs,
    /// Each part's visible outline, but for those in `stale`.
    outlines: Outlines,
    /// The parts (bit [`Part::index`]) whose outlines are still to be taken from the
    /// projection loaded: [`Evaluator::load`] takes none, so that a load no score reads
    /// before the parts are loaded again costs nothing.
    stale: u16,
    /// The union of the parts' regions as runs, and whether it is that of the loaded parts.
    union: Vec<(i64, i64, i64)>,
    union_fresh: bool,
    /// Scratch: the union of some parts' regions.
    some_union: Vec<(i64, i64, i64)>,
    /// How many part and body scores have been computed.
    evaluations: AtomicU64,
}

impl Evaluator {
    /// An evaluator with `config`, checked.
    pub fn new(config: PefConfig) -> Result<Evaluator, PefError> {
        config.validate()?;
        Ok(Evaluator {
            config,
            springs: Springs::new(&config),
            outlines: Outlines::new(),
            stale: 0,
            union: Vec::new(),
            union_fresh: false,
            some_union: Vec::new(),
            evaluations: AtomicU64::new(0),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PefConfig {
        &self.config
    }

    /// How many times a part or the whole body has been scored by this evaluator.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Takes `projection` for scoring: the visible outlines of its parts are taken from it
    /// when a score first reads them, not here (each score is given the projection, which
    /// must stay as drawn until then, as it must for its regions anyway): the tracker draws
    /// and loads poses whose outlines it never reads, a position search's last and the last
    /// angles Algorithm 1 and the polish settle on, before it redraws and loads them again.
    pub fn load(&mut self, _projection: &Projection) {
        self.stale = ALL_PARTS;
        self.union_fresh = false;
    }

    /// Takes the visible outlines of `parts` of `projection` anew, after those were redrawn,
    /// as the scores that read them ask (see [`Evaluator::load`]).
    pub fn load_parts(&mut self, _projection: &Projection, parts: &[Part]) {
        for part in parts {
            self.stale |= bit(*part);
        }
        self.union_fresh = false;
    }

    /// Takes the stale outlines of `projection`: all at once where every one is.
    fn take_stale(&mut self, projection: &Projection) {
        match self.stale {
            0 => {}
            ALL_PARTS => self.outlines.extract(projection),
            stale => {
                for part in Part::ALL.into_iter().filter(|&part| stale & bit(part) != 0) {
                    self.outlines.update(projection, &[part]);
                }
            }
        }
        self.stale = 0;
    }

    /// The PEF of `part` of the loaded projection, moved by `shift` pixels.
    pub fn part(
        &mut self,
        observation: &Observation,
        projection: &Projection,
        part: Part,
        shift: (i64, i64),
    ) -> Score {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        if self.stale & bit(part) != 0 {
            self.outlines.update(projection, &[part]);
            self.stale &= !bit(part);
        }
        let boundary = BoundaryMatch::of(observation, self.outlines.part(part), shift, &self.springs);
        let region = RegionMatch::of(observation, projection.part(part).region(), shift);
        Score::combine(&boundary, &region, self.config.alpha(part.limb_class()), &self.config)
    }

    /// The PEF of the whole body of the loaded projection, moved by `shift` pixels: every
    /// visible outline pixel, and the union of the parts' regions (merged once per load, so
    /// that scoring the same projection at many shifts costs only the look-ups).
    pub fn body(&mut self, observation: &Observation, projection: &Projection, shift: (i64, i64)) -> Score {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        self.take_stale(projection);
        let mut boundary = BoundaryMatch::default();
        for part in Part::ALL {
            boundary.add(observation, self.outlines.part(part), shift, &self.springs);
        }
        if !self.union_fresh {
            let regions = Part::ALL.map(|part| projection.part(part).region());
            union_runs(&regions, &mut self.union);
            self.union_fresh = true;
        }
        let region = RegionMatch::of_runs(observation, &self.union, shift);
        Score::combine(&boundary, &region, self.config.alpha_body, &self.config)
    }

    /// The whole body's region match for `projection` as drawn, its outlines not loaded (not
    /// counted as an evaluation). Its `α E_r` (α for the body) is a lower bound of the body's
    /// S by [`Evaluator::body`] once loaded, the boundary's term being at least 0: a search
    /// over whole poses can skip one whose bound already reaches the best S found.
    pub fn body_region(&mut self, observation: &Observation, projection: &Projection) -> RegionMatch {
        let regions = Part::ALL.map(|part| projection.part(part).region());
        union_runs(&regions, &mut self.some_union);
        RegionMatch::of_runs(observation, &self.some_union, (0, 0))
    }

    /// The PEF of `parts` of the loaded projection taken together as the whole body is: their
    /// visible outline pixels, and the union of their regions, with α for the body. Over every
    /// part, the same as [`Evaluator::body`].
    pub fn body_of(&mut self, observation: &Observation, projection: &Projection, parts: &[Part]) -> Score {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        self.take_stale(projection);
        let mut boundary = BoundaryMatch::default();
        let mut regions = [projection.part(Part::LowerTorso).region(); PART_COUNT];
        for (slot, &part) in regions.iter_mut().zip(parts) {
            boundary.add(observation, self.outlines.part(part), (0, 0), &self.springs);
            *slot = projection.part(part).region();
        }
        union_runs(&regions[..parts.len().min(PART_COUNT)], &mut self.some_union);
        let region = RegionMatch::of_runs(observation, &self.some_union, (0, 0));
        Score::combine(&boundary, &region, self.config.alpha_body, &self.config)
    }

    /// Loads `projection` and evaluates the whole body and every part.
    pub fn evaluate(&mut self, observation: &Observation, projection: &Projection) -> Evaluation {
        self.load(projection);
        Evaluation {
            body: self.body(observation, projection, (0, 0)),
            parts: Part::ALL.map(|part| self.part(observation, projection, part, (0, 0))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose};

    /// The PEF of `parts` of `projection` from their outlines taken now, with `alpha`.
    fn reference(
        observation: &Observation,
        projection: &Projection,
        parts: &[Part],
        alpha: f64,
        config: &PefConfig,
    ) -> Score {
        let mut boundary = BoundaryMatch::default();
        for &part in parts {
            boundary.add(observation, &projection.boundary(part), (0, 0), &Springs::new(config));
        }
        let regions: Vec<_> = parts.iter().map(|&part| projection.part(part).region()).collect();
        let mut runs = Vec::new();
        union_runs(&regions, &mut runs);
        Score::combine(&boundary, &RegionMatch::of_runs(observation, &runs, (0, 0)), alpha, config)
    }

    #[test]
    fn scores_read_the_outlines_of_the_projection_as_last_drawn_and_loaded() {
        let (camera, model, config) =
            (Camera::new(160, 120).unwrap(), BodyModel::new(100.0, 1.0).unwrap(), PefConfig::default());
        let truth = Projection::render(&model, &Pose::standing(80.0, 60.0), &camera, Facing::Right);
        let observation = Observation::new(&truth.mask(), &truth.edges(), 160, 120, config.mu).unwrap();
        let mut pose = Pose::standing(82.0, 61.0);
        let mut projection = Projection::render(&model, &pose, &camera, Facing::Right);
        let mut evaluator = Evaluator::new(config).unwrap();
        evaluator.load(&projection);
        // The knee turned and its part loaded again, as Algorithm 1 does, the rest not taken.
        for angle in [20.0, 35.0] {
            pose.set(Joint::KneeR, angle);
            projection.redraw(&model, &pose, Part::ShankR.subtree());
            evaluator.load_parts(&projection, &[Part::ShankR]);
            let alpha = config.alpha(Part::ShankR.limb_class());
            assert_eq!(
                evaluator.part(&observation, &projection, Part::ShankR, (0, 0)),
                reference(&observation, &projection, &[Part::ShankR], alpha, &config)
            );
        }
        // The whole body, with the feet left to take and then with every outline to take.
        evaluator.load_parts(&projection, &[Part::FootR, Part::FootL]);
        let expected = reference(&observation, &projection, &Part::ALL, config.alpha_body, &config);
        assert_eq!(evaluator.body(&observation, &projection, (0, 0)), expected);
        evaluator.load(&projection);
        assert_eq!(evaluator.body_of(&observation, &projection, &Part::ALL), expected);
    }
}
