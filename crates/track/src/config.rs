//! The tracker's constants, in one place.

use gaitrs_body::{Joint, Shown};
use gaitrs_pef::PefConfig;
use thiserror::Error;

/// A configuration value outside its valid range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("config {name} = {} is outside its valid range [{min}, {max}]", Shown(*.value))]
pub struct ConfigError {
    /// The field's name.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
}

/// Passes of the hierarchical search per frame: two, measured on clean synthetic walks (one
/// leaves the near limbs drifting; three let the far leg swap with the near one more often).
const PASSES_DEFAULT: u32 = 2;

/// The failure threshold: measured with benchmarks/track_accuracy.py, lower is more accurate
/// and slower; at 0.02 the near knee is 2.9° against 28.6° without recovery. Measured again at
/// 0.018 when the feet stopped growing with the build (`gaitrs_body::BodyModel`): the walkers'
/// S fell (median 0.0218 to 0.0213 on the 24 walkers), 7 % fewer frames passed 0.02 and were
/// initialized again, and the near arm, which recovery resets, drifted longer (near elbow 3.49°
/// to 3.75° on 72 walkers). At 0.018 every figure on the 72 walkers is below the old model's at
/// 0.02 (near / far hip 0.67 / 0.89°, knee 1.36 / 1.64°, ankle 2.33 / 2.37°, shoulder 2.24 /
/// 3.94°, elbow 3.33 / 5.08°, against 0.69 / 0.91°, 1.47 / 1.73°, 2.39 / 2.50°, 2.44 / 4.07°,
/// 3.49 / 5.29°), for 8 % more PEF evaluations per frame (442 against 410); 0.019 left the
/// elbows 0.1° worse.
const FAILURE_DEFAULT: f64 = 0.018;

/// The most a joint's angle changes from one frame to the next in walking at 25 frames/s,
/// degrees, either side: measured on the eight gait cycles `gaitrs.synth` renders
/// (python/gaitrs/data/gait_cycles.json, each at its own cadence, 0.81–0.88 strides/s), the
/// largest change over each cycle sampled at 25 frames/s: hip 8.1°, knee 17.5°, ankle 17.8°,
/// shoulder 3.3°, elbow 4.2°. [`TrackConfig::change_window`] scales it.
pub fn frame_change(joint: Joint) -> f64 {
    match joint {
        Joint::HipL | Joint::HipR => 8.1,
        Joint::KneeL | Joint::KneeR => 17.5,
        Joint::AnkleL | Joint::AnkleR => 17.8,
        Joint::ShoulderL | Joint::ShoulderR => 3.3,
        Joint::ElbowL | Joint::ElbowR => 4.2,
    }
}

/// The constants of the hierarchical search (method.md §5; the paper's Sec. 5). The paper
/// gives none of their values; ours are stated with each field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackConfig {
    /// r: the global position is searched over a (2r + 1)² pixel window around its prediction,
    /// Eq. (8). The paper found prediction errors mostly under 3 px; ours: 3.
    pub search_radius: u32,
    /// γ: Algorithm 1's step is `γ/(k+1) · Δθ` at iteration k. Ours: 1.5, so that a part's
    /// first step covers one and a half times what its force asks.
    pub gamma: f64,
    /// ε: Algorithm 1 stops when a step is smaller than this, degrees. Ours: 0.05°.
    pub epsilon: f64,
    /// δ: Algorithm 1 stops when the part's S is below this. Ours: 0.005.
    pub delta: f64,
    /// K: Algorithm 1 stops after this many iterations. Ours: 8.
    pub max_iterations: u32,
    /// The polish of each joint but the far arm's after Algorithm 1 ([`crate::polish`]): its
    /// first step, degrees, halved each round. Ours: 2°, so that three rounds reach ±3.5° at 0.5°.
    pub polish_step: f64,
    /// Rounds of the polish; 0 leaves Algorithm 1's angles as they are. Ours: 3. On
    /// benchmarks/track_accuracy.py's 24 walkers 2 rounds gave the same mean error over the ten
    /// joints (2.97° against 2.96°) at 565 PEF evaluations per frame against 655, but on
    /// segmented silhouettes the pelvis 1.17 px against 0.94 and the legs 0.1–0.3° worse, and
    /// more frames past the failure threshold, whose recoveries swap the legs of short passes.
    pub polish_rounds: u32,
    /// The far arm follows the walker's rhythm ([`crate::rhythm`]) instead of its own, mostly
    /// hidden, outline. Ours: on.
    pub mirror_far_arm: bool,
    /// How many times per frame the whole hierarchy is searched (position, then every joint);
    /// the paper searches it once. Ours: 2.
    pub passes: u32,
    /// How many of the passes refine the arms (the first ones; the legs and the position are
    /// refined in every pass). Ours: 1 — measured with benchmarks/track_accuracy.py, a second
    /// pass lets the arms drift (near elbow 4.3° against 4.1° with one) and costs a sixth of
    /// the frame's PEF evaluations.
    pub arm_passes: u32,
    /// Failure threshold (Sec. 5.3): a tracked frame whose whole-body S exceeds it is
    /// initialized again from the key poses, and the better of the two kept. Ours: 0.018.
    pub failure_score: f64,
    /// The failure threshold relative to how well the walker is usually fitted: when above 0,
    /// a frame is initialized again only if its S also exceeds this times the median S of the
    /// last frames (up to a gait cycle's). Real silhouettes fit worse than synthetic ones, and
    /// the absolute threshold alone sends a quarter of the real indoor video's frames to
    /// recovery. But recovery is also what resets a drifting arm: measured, 1.5 cut the real
    /// video's recoveries from 81 to 16 and its hip jumps over 20° from 23 to 10, and its time
    /// by 17 %, while its elbows drifted past 120° and the synthetic near elbow went from 4.3°
    /// to 7.8° (benchmarks/track_accuracy.py). Ours: 0, the absolute threshold alone.
    pub failure_ratio: f64,
    /// The weight of the silhouette's uncovered fraction beside S where whole poses are compared
    /// ([`crate::Tracker`]'s choice of key pose and whether a recovery is kept): S does not count
    /// silhouette the model leaves unexplained, so on a real walker that the model fits loosely
    /// (S 0.09–0.2, every frame past the failure threshold and initialized again) a key pose
    /// with both legs drawn over one leg won as often as the right one, and a backward-reaching
    /// swing leg was lost. 0 compares by S alone, as the paper does. Ours: 0.5. Measured on the
    /// real indoor video (processed 600, 640 and 680 px wide, legs judged against the
    /// silhouette's own stride, docs/manual.md): the wrong foot ahead in 80 of the three sizes' 462
    /// window frames with 0, 52 with 0.3, 60 with 0.4, 59 with 0.5, 58 with 0.7, 59 with 1.0. On
    /// benchmarks/track_accuracy.py's 24 walkers (true silhouettes) 0 / 0.3 / 0.5 gave near and
    /// far shoulders 2.75 / 2.33 / 2.14° and 4.21 / 3.95 / 3.78°, elbows 3.70 / 3.80 / 3.51° and
    /// 5.41 / 5.57 / 5.30°, knees 1.41 / 1.57 / 1.48° and 1.75 / 1.84 / 1.68°, ankles 2.23 /
    /// 2.37 / 2.31° and 2.48 / 2.50 / 2.49°, far hip 1.06 / 1.00 / 0.96°: 0.3 cost the elbows,
    /// knees and ankles 0.02–0.16°, 0.5 only the near knee and ankle 0.07–0.08° (on 72 walkers
    /// 0 / 0.5: near shoulder 2.87 / 2.44°, near elbow 3.59 / 3.49°, near knee 1.44 / 1.47°,
    /// near ankle 2.31 / 2.39°); with the fitted model and on segmented silhouettes 0.5 was
    /// better than 0.3 on 19 of the 22 figures (equal on one, 0.01 px and 0.06° worse on two).
    /// The trade is of a different key pose now and then, a few sequences apart.
    pub coverage_weight: f64,
    /// How much the near arm's predicted angles are what they were a gait cycle before
    /// ([`crate::rhythm::Rhythm::repeated`]), against Eq. (9)'s constant velocity, once a cycle
    /// is known: 0 is Eq. (9) alone, 1 the last cycle alone. Where the forearm lies over the
    /// torso the silhouette cannot tell its angle and Algorithm 1 keeps the prediction, so
    /// Eq. (9) carries a drift on; the arm's own rhythm does not. Ours: 1. On
    /// benchmarks/track_accuracy.py's 24 walkers 0 / 0.5 / 1 gave the near elbow 4.06 / 3.62 /
    /// 3.60°, the near shoulder 3.49 / 3.51 / 3.53°, the pelvis 0.65 / 0.60 / 0.55 px.
    pub arm_rhythm: f64,
    /// While the walker is cut by the image's side, every joint is predicted as it was a gait
    /// cycle before ([`crate::rhythm::Rhythm::repeated`], once a cycle is known) instead of by
    /// Eq. (9): a limb out of the image has no outline or region to correct the prediction, so
    /// Eq. (9)'s constant velocity carried it on unchecked (a leaving walker's near hip ran 8°
    /// a frame to 77° off in ten frames). Ours: on. On benchmarks/track_accuracy.py's 24
    /// walkers off / on gave near and far hip 1.29 / 0.72° and 1.52 / 0.96°, knee 1.98 / 1.48°
    /// and 2.33 / 1.68°, ankle 2.89 / 2.31° and 2.81 / 2.49°, pelvis 0.57 / 0.46 px, the arms
    /// unchanged; on 72 walkers the same gains (near ankle 2.96 / 2.39°); on the real indoor
    /// video's stride windows (three sizes, see `coverage_weight`) 56 / 59 frames wrong.
    pub cut_rhythm: bool,
    /// The window of a tracked frame's joint angles, as Eq. (8)'s is of its position: Eq. (9)'s
    /// prediction and the refinement (Algorithm 1 and the polish) keep each joint within this
    /// many times its [`frame_change`] of its angle in the last frame. An initialization or a
    /// recovery searches the whole motion range. 0 turns it off. [`frame_change`] is measured at
    /// 25 frames/s: for slower frames scale this by 25 / fps (Python's
    /// `gaitrs.pipeline.config_for(fps)` does, as `gaitrs track` does). Where the silhouette does not
    /// hold a limb, Algorithm 1 can turn it anywhere in one frame: on the real indoor video with
    /// recovery off, a near knee went from −9° to 150° (the shank folded into the thigh's
    /// silhouette) in one frame. Ours: 1. Measured off / on (the ankles by Algorithm 1 too,
    /// before they were polished only, see `tracker::polished_only`), benchmarks/track_accuracy.py's
    /// 24 walkers: near and far hip 0.73 / 0.70° and 0.95 / 0.82°, knee 1.40 / 1.27° and 1.65 /
    /// 1.36°, ankle 2.27 / 2.12° and 2.40 / 2.21°, shoulder 2.16 / 1.81° and 3.81 / 3.67°,
    /// elbow 3.51 / 2.76° and 5.20 / 4.78°, pelvis 0.46 / 0.46 px, PEF evaluations per frame
    /// 438 / 429; on 72 walkers every figure lower too (near knee 1.36 / 1.20°, near elbow 3.33
    /// / 2.81°); with the fitted model every figure lower but the near hip and ankle (0.77 /
    /// 0.80°, 2.58 / 2.59°), on segmented silhouettes every figure lower or equal. On the real
    /// indoor video (600, 640 and 680 px wide, see `coverage_weight`) the wrong foot ahead in
    /// 59 / 52 of the 462 window frames, the knees' mean frame-to-frame second difference 14.7°
    /// / 11.4°, recoveries 324 / 248, but an ankle at its range's end in 21 / 28 % of the
    /// frames. With the ankles polished only, off / 0.7 / 1 / 1.5 / 2: on the real video the
    /// wrong foot ahead in 52 / 95 / 49 / 52 / 56 frames, the knees' second difference 14.5 /
    /// 11.2 / 11.0 / 12.3 / 13.1°, an ankle at its range's end in 10 / 10 / 17 / 14 / 11 % (with
    /// fewer recoveries, 288 / 262 / 214 / 244 / 258, the ankles' slips are reset less often);
    /// on the 24 walkers near and far shoulder 2.79 / 2.00 / 2.08° (off / 1 / 1.5) and 4.21 /
    /// 3.88 / 3.86°, elbow 3.91 / 2.86 / 3.23° and 5.50 / 4.75 / 5.03°, knee 1.36 / 1.14 / 1.15°
    /// and 1.60 / 1.49 / 1.44°. Windows on the legs alone cost the shoulders 0.3°.
    pub change_window: f64,
    /// The refiner: 0 refines by forces, the hierarchical search with Algorithm 1 (the paper's
    /// method, ours); N > 0 by a particle filter of N particles over the whole pose instead
    /// ([`crate::particle`]), to compare the two. A tracker restored from its state starts
    /// its cloud again at the last pose.
    pub particles: u32,
    /// The particle filter's layers per frame: 1 is CONDENSATION, more anneal. Ours: 1.
    pub particle_layers: u32,
    /// The particle filter's noise on each joint angle, degrees (a third of it in pixels on
    /// the position). Ours: 4°, about a frame's change of a knee at 25 frames/s.
    pub particle_spread: f64,
    /// The pose evaluation function's constants.
    pub pef: PefConfig,
}

impl Default for TrackConfig {
    fn default() -> Self {
        TrackConfig {
            search_radius: 3,
            gamma: 1.5,
            epsilon: 0.05,
            delta: 0.005,
            max_iterations: 8,
            polish_step: 2.0,
            polish_rounds: 3,
            mirror_far_arm: true,
            passes: PASSES_DEFAULT,
            arm_passes: 1,
            failure_score: FAILURE_DEFAULT,
            failure_ratio: 0.0,
            arm_rhythm: 1.0,
            cut_rhythm: true,
            coverage_weight: 0.5,
            change_window: 1.0,
            particles: 0,
            particle_layers: 1,
            particle_spread: 4.0,
            pef: PefConfig::default(),
        }
    }
}

/// The valid range of each whole-number field, in one place for [`TrackConfig::validate`] and
/// [`TrackConfig::count`].
const COUNT_RANGES: [(&str, u32, u32); 7] = [
    ("search_radius", 0, 50),
    ("max_iterations", 0, 1000),
    ("polish_rounds", 0, 20),
    ("passes", 1, 20),
    ("arm_passes", 0, 20),
    ("particles", 0, 100_000),
    ("particle_layers", 1, 50),
];

impl TrackConfig {
    /// Checks every field lies in its valid range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let check = |name, value: f64, min, max| {
            if value.is_finite() && (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(ConfigError { name, value, min, max })
            }
        };
        let counts = [
            self.search_radius,
            self.max_iterations,
            self.polish_rounds,
            self.passes,
            self.arm_passes,
            self.particles,
            self.particle_layers,
        ];
        for ((name, min, max), value) in COUNT_RANGES.into_iter().zip(counts) {
            check(name, f64::from(value), f64::from(min), f64::from(max))?;
        }
        check("gamma", self.gamma, 0.0, 10.0)?;
        check("epsilon", self.epsilon, 0.0, 10.0)?;
        check("delta", self.delta, 0.0, 1.0)?;
        check("polish_step", self.polish_step, 0.0, 45.0)?;
        check("failure_score", self.failure_score, 0.0, 1.0)?;
        check("failure_ratio", self.failure_ratio, 0.0, 100.0)?;
        check("arm_rhythm", self.arm_rhythm, 0.0, 1.0)?;
        check("coverage_weight", self.coverage_weight, 0.0, 10.0)?;
        check("change_window", self.change_window, 0.0, 100.0)?;
        check("particle_spread", self.particle_spread, 0.0, 90.0)?;
        self.pef.validate().map_err(|_| ConfigError { name: "pef", value: f64::NAN, min: 0.0, max: 0.0 })
    }

    /// `value` for the whole-number field `name` (`search_radius`, `max_iterations`,
    /// `polish_rounds`, `passes`, `arm_passes`, `particles`, `particle_layers`), checked against
    /// its range: for callers whose integers may be negative or beyond `u32`.
    pub fn count(name: &'static str, value: i64) -> Result<u32, ConfigError> {
        let (_, min, max) =
            COUNT_RANGES.into_iter().find(|(field, _, _)| *field == name).unwrap_or((name, 0, 0));
        u32::try_from(value).ok().filter(|v| (min..=max).contains(v)).ok_or(ConfigError {
            name,
            value: value as f64,
            min: f64::from(min),
            max: f64::from(max),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_is_checked_against_its_fields_range() {
        assert_eq!(TrackConfig::count("passes", 3), Ok(3));
        assert_eq!(TrackConfig::count("passes", 0).unwrap_err().min, 1.0);
        assert_eq!(TrackConfig::count("search_radius", -1).unwrap_err().value, -1.0);
        assert_eq!(TrackConfig::count("particles", i64::MAX).unwrap_err().max, 100_000.0);
    }

    #[test]
    fn the_default_config_is_valid_and_each_count_at_its_bounds_too() {
        assert_eq!(TrackConfig::default().validate(), Ok(()));
        for (name, min, max) in COUNT_RANGES {
            assert_eq!(TrackConfig::count(name, i64::from(min)), Ok(min));
            assert_eq!(TrackConfig::count(name, i64::from(max)), Ok(max));
            assert!(TrackConfig::count(name, i64::from(max) + 1).is_err());
        }
    }
}
