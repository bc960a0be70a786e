//! The hierarchical search frame by frame: predict, search the global position, refine each
//! joint along each chain from the root (Sec. 5).

use gaitrs_body::{
    BodyModel, Camera, Facing, JOINT_COUNT, Joint, Landmarks, LimbClass, Part, Pose, Projection, floor,
};
use gaitrs_pef::{Evaluator, Observation, Score};

use crate::config::{ConfigError, TrackConfig, frame_change};
use crate::footing::{self, Sole};
use crate::identity;
use crate::occlusion;
use crate::particle::{ParticleFilter, Sampling};
use crate::polish::{polish_arm, polish_joint};
use crate::position::{predict_position, search_position};
use crate::refine::refine_joint;
use crate::rhythm::Rhythm;

/// How a frame went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Tracked from the previous frame.
    Tracked,
    /// The given starting pose, refined.
    Started,
    /// Initialized from the key poses (Sec. 5.3).
    Initialized,
    /// Tracking failed (S above the failure threshold); initialized again, which fitted better.
    Recovered,
    /// Fitted, but the silhouette and the model disagree far more than they usually do for this
    /// walker: part of her hidden, her silhouette merged with something else, or the fit gone
    /// wrong ([`crate::occlusion`]). The pose is the best fit found, not a measurement.
    Uncertain,
    /// No foreground in the frame.
    NoPerson,
}

/// The outcome of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The pose found, `None` without a person.
    pub pose: Option<Pose>,
    /// Its whole-body S.
    pub score: Option<f64>,
    /// How the frame went.
    pub status: Status,
}

/// The last tracked frames: what Eq. (8) and (9) predict from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct History {
    /// The last frame's pose.
    pub pose: Pose,
    /// The frame before's, if it was tracked too.
    pub before: Option<Pose>,
    /// The last frame's foreground centroid.
    pub centroid: (f64, f64),
}

/// The refinement order: each chain from the root, near leg, far leg, near arm, far arm.
fn chains(facing: Facing) -> [&'static [Joint]; 4] {
    use Joint::*;
    let (right_leg, left_leg): (&[Joint], &[Joint]) = (&[HipR, KneeR, AnkleR], &[HipL, KneeL, AnkleL]);
    let (right_arm, left_arm): (&[Joint], &[Joint]) = (&[ShoulderR, ElbowR], &[ShoulderL, ElbowL]);
    match facing {
        Facing::Right => [right_leg, left_leg, right_arm, left_arm],
        Facing::Left => [left_leg, right_leg, left_arm, right_arm],
    }
}

/// How many frames' worth the key poses' mean arm angle counts for against the near arm's
/// own angles so far, in the far arm's anti-symmetric prediction of the first cycle.
const PRIOR_FRAMES: f64 = 10.0;

/// The far arm's joints, which [`Rhythm::mirror`] predicts.
fn far_arm(facing: Facing) -> [Joint; 2] {
    match facing {
        Facing::Right => [Joint::ShoulderL, Joint::ElbowL],
        Facing::Left => [Joint::ShoulderR, Joint::ElbowR],
    }
}

/// The near arm's shoulder and elbow in `facing`.
fn near_arm(facing: Facing) -> [Joint; 2] {
    far_arm(facing).map(Joint::opposite)
}

/// Tracks one walker through a sequence of observations.
#[derive(Debug)]
pub struct Tracker {
    model: BodyModel,
    key_poses: Vec<[f64; JOINT_COUNT]>,
    config: TrackConfig,
    facing: Facing,
    projection: Projection,
    evaluator: Evaluator,
    history: Option<History>,
    rhythm: Rhythm,
    filter: ParticleFilter,
    /// Each joint's mean angle over the key poses, both sides.
    arm_means: [f64; JOINT_COUNT],
    /// The last fit's S over the parts the search fits (see [`Tracker::fitted_parts`]).
    fitted_score: Option<f64>,
    /// The whole-body PEF of the last pose fitted.
    last_body: Option<Score>,
    /// The last frame's evidence of its limbs' identity ([`Tracker::evidence`]).
    evidence: Option<[f64; 2]>,
    /// The last pose's feet on the image ([`Tracker::soles`]).
    soles: Option<[Sole; 2]>,
}

impl Tracker {
    /// A tracker for `model` seen by `camera`, initializing from `key_poses` (angles in
    /// [`Joint::ALL`] order).
    pub fn new(
        model: BodyModel,
        camera: &Camera,
        config: TrackConfig,
        key_poses: Vec<[f64; JOINT_COUNT]>,
    ) -> Result<Tracker, ConfigError> {
        config.validate()?;
        let evaluator = Evaluator::new(config.pef).expect("validated with the config");
        let mut arm_means = [0.0; JOINT_COUNT];
        for joint in Joint::ALL {
            let sum: f64 = key_poses.iter().map(|a| a[joint.index()] + a[joint.opposite().index()]).sum();
            arm_means[joint.index()] = sum / (2 * key_poses.len()).max(1) as f64;
        }
        Ok(Tracker {
            model,
            key_poses,
            config,
            facing: Facing::Right,
            projection: Projection::new(camera),
            evaluator,
            history: None,
            rhythm: Rhythm::default(),
            filter: ParticleFilter::new(0),
            arm_means,
            fitted_score: None,
            last_body: None,
            evidence: None,
            soles: None,
        })
    }

    /// The walker's facing.
    pub fn facing(&self) -> Facing {
        self.facing
    }

    /// How many times the PEF has scored a part or the whole body for this tracker.
    pub fn evaluations(&self) -> u64 {
        self.evaluator.evaluations()
    }

    /// What the next frame is predicted from: the facing, the last frames (`None` when the
    /// next frame will be initialized) and the rhythm of the frames since the walker was last
    /// found or turned. With [`Tracker::restore`] a long job can be split.
    pub fn state(&self) -> (Facing, Option<History>, &Rhythm) {
        (self.facing, self.history, &self.rhythm)
    }

    /// Continues from a [`Tracker::state`].
    pub fn restore(&mut self, facing: Facing, history: Option<History>, rhythm: Rhythm) {
        (self.facing, self.history, self.rhythm) = (facing, history, rhythm);
    }

    /// Starts from a known pose and facing in `observation`: refines it and takes it as the
    /// first tracked frame.
    pub fn start(&mut self, pose: Pose, facing: Facing, observation: &Observation) -> Step {
        self.facing = facing;
        self.history = None;
        self.rhythm.clear();
        let step = match observation.foreground_centroid() {
            None => Step { pose: None, score: None, status: Status::NoPerson },
            Some(centroid) => self.fit(pose, centroid, observation, Status::Started),
        };
        self.remember(step)
    }

    /// Initializes from `key_poses` (Sec. 5.3): each is placed at the foreground's centroid,
    /// standing on its lowest row, in both facings; the one with the least whole-body S is
    /// refined by the hierarchical search and becomes the first tracked frame.
    pub fn initialize(&mut self, observation: &Observation) -> Step {
        let step = self.initialize_fit(observation, &Facing::BOTH);
        self.remember(step)
    }

    /// Tracks the next frame: Eq. (8) and (9) predict, the position is searched and each joint
    /// refined. The first frame with a person, and a frame whose S passes the failure
    /// threshold, are initialized from the key poses (for a failure, only if that fits better).
    pub fn step(&mut self, observation: &Observation) -> Step {
        let step = self.step_fit(observation);
        let step = self.mark_uncertain(step, observation);
        self.evidence = self.weigh_identity(&step, observation);
        self.soles = step.pose.map(|pose| {
            footing::soles(
                observation,
                &Landmarks::of_pose(&self.model, &pose, self.projection.camera(), self.facing),
            )
        });
        self.remember(step)
    }

    /// The last pose's left and right feet on the image ([`footing::soles`]): where the
    /// silhouette's sole lies under each, which tells over a run which foot is the near one
    /// ([`footing::Floor`]). `None` without a pose.
    pub fn soles(&self) -> Option<[Sole; 2]> {
        self.soles
    }

    /// The last frame's evidence of its limbs' identity, from the image alone: how much the
    /// whole-body S rises when the legs, and when the arms, are exchanged side for side
    /// ([`identity::exchanged`]); negative where the exchanged pose fits better. `None`
    /// without a pose. Depth alone tells the two labellings apart (the near limbs drawn a
    /// little larger and in front of the far ones), so the numbers are small, but over a run
    /// of frames they add up ([`identity::Labeller`]).
    pub fn evidence(&self) -> Option<[f64; 2]> {
        self.evidence
    }

    /// [`Tracker::evidence`] of a frame's `step`.
    fn weigh_identity(&mut self, step: &Step, observation: &Observation) -> Option<[f64; 2]> {
        let (pose, score) = (step.pose?, step.score?);
        let mut rise = [0.0; 2];
        for (limbs, rise) in [identity::Limbs::Legs, identity::Limbs::Arms].into_iter().zip(&mut rise) {
            *rise = self.body_score(&identity::exchanged(&pose, limbs), observation).score - score;
        }
        Some(rise)
    }

    /// `step` marked [`Status::Uncertain`] when its fit says the walker was not seen whole. Not
    /// where she is cut by the image's side: the model drawn past the border scores S high
    /// however well it fits what is in view (and `gaitrs track` marks those frames already).
    fn mark_uncertain(&mut self, step: Step, observation: &Observation) -> Step {
        if step.pose.is_none() || step.status == Status::Started {
            return step;
        }
        if touches_side(observation) {
            return step;
        }
        let typical = self.rhythm.typical_score().filter(|_| self.rhythm.facing() == Some(self.facing));
        // The fit's own score, kept by `score_fit` for the pose kept: not drawn and scored again.
        let Some(body) = self.last_body else { return step };
        let fitted = self.fitted_score.unwrap_or(body.score);
        if occlusion::uncertain(fitted, &body, observation, typical) {
            Step { status: Status::Uncertain, ..step }
        } else {
            step
        }
    }

    /// The whole-body PEF of `pose` in the tracker's facing.
    fn body_score(&mut self, pose: &Pose, observation: &Observation) -> gaitrs_pef::Score {
        self.projection.draw(&self.model, pose, self.facing);
        self.evaluator.load(&self.projection);
        self.evaluator.body(observation, &self.projection, (0, 0))
    }

    /// [`Tracker::initialize`] but for the rhythm, trying the key poses in `facings`. A key
    /// pose whose region match alone shows it cannot beat the best so far is not scored whole
    /// ([`Evaluator::body_region`]): the same one is chosen, without its outlines taken.
    fn initialize_fit(&mut self, observation: &Observation, facings: &[Facing]) -> Step {
        let (Some(centroid), Some((_, bottom))) =
            (observation.foreground_centroid(), observation.foreground_rows())
        else {
            self.history = None;
            return Step { pose: None, score: None, status: Status::NoPerson };
        };
        let camera = *self.projection.camera();
        let weight = coverage_weight(&self.config, observation);
        let mut best: Option<(f64, Pose, Facing)> = None;
        let alpha = self.evaluator.config().alpha_body;
        for &facing in facings {
            for angles in &self.key_poses {
                let mut pose = Pose { x: centroid.0, y: 0.0, angles: *angles };
                pose.y = floor::pose_y_on_floor(&self.model, &pose, &camera, bottom as f64);
                // A model as wide as the camera's focal length stands nowhere on the floor: the
                // placement runs off past any valid pose (found by tests/fuzz.rs: a 2,500-px
                // walker in a 96 × 80 image, placed at y = −1.8e6).
                if pose.validate().is_err() {
                    continue;
                }
                self.projection.draw(&self.model, &pose, facing);
                // Whether the region alone rules the pose out, before its outlines are taken.
                let region = self.evaluator.body_region(observation, &self.projection);
                let bound = (alpha * region.error()).clamp(0.0, 1.0);
                if best.is_some_and(|(s, _, _)| {
                    explains(bound, region.error(), region.area, observation, weight) >= s
                }) {
                    continue;
                }
                self.evaluator.load(&self.projection);
                let body = self.evaluator.body(observation, &self.projection, (0, 0));
                let score = explained(&body, observation, weight);
                if best.is_none_or(|(s, _, _)| score < s) {
                    best = Some((score, pose, facing));
                }
            }
        }
        let Some((_, pose, facing)) = best else {
            return Step { pose: None, score: None, status: Status::NoPerson };
        };
        self.facing = facing;
        self.history = None;
        self.fit(pose, centroid, observation, Status::Initialized)
    }

    /// [`Tracker::step`] but for the rhythm.
    fn step_fit(&mut self, observation: &Observation) -> Step {
        let Some(centroid) = observation.foreground_centroid() else {
            self.history = None;
            return Step { pose: None, score: None, status: Status::NoPerson };
        };
        let Some(history) = self.history else {
            return self.initialize_fit(observation, &Facing::BOTH);
        };
        let tracked = self.track(history, centroid, observation);
        let tracked_fit = self.fitted_score;
        if !self.failed(tracked_fit) {
            return tracked;
        }
        let weight = coverage_weight(&self.config, observation);
        let tracked_body = self.last_body;
        let tracked_explained =
            tracked_body.map_or(f64::INFINITY, |body| explained(&body, observation, weight));
        let (facing, kept) = (self.facing, self.history);
        let cloud = (self.config.particles > 0).then(|| self.filter.clone());
        // A walker cut by the image's side shows too little to tell her facing: a recovery there
        // keeps the facing tracked so far.
        let facings: &[Facing] = if touches_side(observation) { &[facing] } else { &Facing::BOTH };
        let recovered = self.initialize_fit(observation, facings);
        // The better fit by the whole body's S (and the silhouette it leaves uncovered): by the
        // fitted parts' alone, a pose placed mostly outside the image scores well on its few
        // parts in view (measured: a walker leaving the image was taken 110 px above the truth).
        let recovered_explained =
            self.last_body.map_or(f64::INFINITY, |body| explained(&body, observation, weight));
        if recovered.pose.is_some() && recovered_explained < tracked_explained {
            Step { status: Status::Recovered, ..recovered }
        } else {
            (self.facing, self.history, self.fitted_score, self.last_body) =
                (facing, kept, tracked_fit, tracked_body);
            if let Some(cloud) = cloud {
                self.filter = cloud;
            }
            tracked
        }
    }

    /// Whether a tracked frame's S calls for initializing again (Sec. 5.3): above the failure
    /// threshold and, once the last frames show how well this walker is usually fitted, above
    /// [`TrackConfig::failure_ratio`] times that.
    fn failed(&self, score: Option<f64>) -> bool {
        let Some(score) = score else { return true };
        let typical = self.rhythm.typical_score().filter(|_| self.rhythm.facing() == Some(self.facing));
        let relative = self.config.failure_ratio;
        score > self.config.failure_score && (relative <= 0.0 || typical.is_none_or(|t| score > relative * t))
    }

    /// Adds a frame's outcome to the rhythm: its pose and the S of the parts fitted, or a
    /// break without one.
    fn remember(&mut self, step: Step) -> Step {
        match (step.pose, self.fitted_score) {
            (Some(pose), Some(score)) => self.rhythm.push(pose, score, self.facing),
            _ => self.rhythm.clear(),
        }
        step
    }

    /// One frame tracked from `history`.
    fn track(&mut self, history: History, centroid: (f64, f64), observation: &Observation) -> Step {
        let mut predicted = history.pose;
        let cut = touches_side(observation);
        // A silhouette holding more than the walker moves with the other thing too.
        let merged = occlusion::merged(&self.body_score(&history.pose, observation), observation);
        (predicted.x, predicted.y) = match history.before {
            Some(before) if merged || cut => {
                (2.0 * history.pose.x - before.x, 2.0 * history.pose.y - before.y)
            }
            _ => predict_position((history.pose.x, history.pose.y), history.centroid, centroid),
        };
        if let Some(before) = history.before {
            for joint in Joint::ALL {
                let (min, max) = joint.motion_range();
                let rate = history.pose.get(joint) - before.get(joint);
                let (low, high) = self.window(joint, Status::Tracked);
                predicted.set(joint, (history.pose.get(joint) + rate).clamp(min, max).clamp(low, high));
            }
        }
        // Cut by the image's side, a limb out of view has nothing to correct Eq. (9) with.
        if cut && self.config.cut_rhythm {
            for joint in Joint::ALL {
                if let Some(repeated) = self.rhythm.repeated(joint, self.facing) {
                    predicted.set(joint, repeated);
                }
            }
        }
        let weight = self.config.arm_rhythm;
        for joint in near_arm(self.facing) {
            if let Some(repeated) = self.rhythm.repeated(joint, self.facing).filter(|_| weight > 0.0) {
                predicted.set(joint, weight * repeated + (1.0 - weight) * predicted.get(joint));
            }
        }
        self.fit(predicted, centroid, observation, Status::Tracked)
    }

    /// The angles `joint` may take in a fit of `status`: in a tracked frame, its window
    /// ([`TrackConfig::change_window`]) about its angle in the last frame; else its motion range.
    fn window(&self, joint: Joint, status: Status) -> (f64, f64) {
        let (min, max) = joint.motion_range();
        let width = self.config.change_window * frame_change(joint);
        match self.history {
            Some(history) if status == Status::Tracked && width > 0.0 => {
                let last = history.pose.get(joint);
                ((last - width).clamp(min, max), (last + width).clamp(min, max))
            }
            _ => (min, max),
        }
    }

    /// The parts the search fits: all but the far arm where it follows the rhythm
    /// ([`TrackConfig::mirror_far_arm`]).
    fn fitted_parts(&self) -> &'static [Part] {
        use Part::*;
        match (self.config.mirror_far_arm, self.facing) {
            (false, _) => &Part::ALL,
            (true, Facing::Right) => &[
                LowerTorso, UpperTorso, Neck, Head, ThighL, ShankL, FootL, ThighR, ShankR, FootR, UpperArmR,
                ForearmR,
            ],
            (true, Facing::Left) => &[
                LowerTorso, UpperTorso, Neck, Head, ThighL, ShankL, FootL, ThighR, ShankR, FootR, UpperArmL,
                ForearmL,
            ],
        }
    }

    /// Draws the pose a fit ended at and scores it: returns the whole body's S, and keeps the
    /// S of the parts fitted ([`Tracker::fitted_parts`]), which says whether the fit failed.
    /// A far arm the rhythm places is not fitted, and its misfit is no failure of the search
    /// (measured on clean frames of a 200-px walker: it alone took S past the failure
    /// threshold in a third of the frames, and initializing again cannot mend it).
    fn score_fit(&mut self, pose: &Pose, observation: &Observation) -> f64 {
        let body = self.body_score(pose, observation);
        let parts = self.fitted_parts();
        let fitted = if parts.len() == Part::ALL.len() {
            body.score
        } else {
            self.evaluator.body_of(observation, &self.projection, parts).score
        };
        (self.fitted_score, self.last_body) = (Some(fitted), Some(body));
        body.score
    }

    /// [`Tracker::fit`] by the particle filter: from the cloud moved as the last frames moved,
    /// or, without a history, from `predicted` alone.
    fn fit_particles(
        &mut self,
        predicted: Pose,
        centroid: (f64, f64),
        observation: &Observation,
        status: Status,
    ) -> Step {
        let mut motion = Pose { x: 0.0, y: 0.0, angles: [0.0; JOINT_COUNT] };
        match self.history {
            Some(history) => {
                (motion.x, motion.y) = (predicted.x - history.pose.x, predicted.y - history.pose.y);
                for joint in Joint::ALL {
                    motion.set(joint, predicted.get(joint) - history.pose.get(joint));
                }
            }
            None => self.filter.clear(),
        }
        let config = &self.config;
        let sampling = Sampling {
            particles: config.particles as usize,
            layers: config.particle_layers,
            spread: config.particle_spread,
        };
        let pose = self.filter.step(
            &predicted,
            &motion,
            sampling,
            &self.model,
            self.facing,
            observation,
            (&mut self.projection, &mut self.evaluator),
        );
        let score = self.score_fit(&pose, observation);
        let before = self.history.map(|history| history.pose);
        self.history = Some(History { pose, before, centroid });
        Step { pose: Some(pose), score: Some(score), status }
    }

    /// Position search, then Algorithm 1 joint by joint, from `predicted`.
    fn fit(
        &mut self,
        predicted: Pose,
        centroid: (f64, f64),
        observation: &Observation,
        status: Status,
    ) -> Step {
        let (model, config, facing) = (&self.model, &self.config, self.facing);
        if config.particles > 0 {
            return self.fit_particles(predicted, centroid, observation, status);
        }
        let mut pose = predicted;
        let far_arm = far_arm(facing);
        let mirrored = self.rhythm.mirror(far_arm, facing).filter(|_| config.mirror_far_arm);
        if let Some(angles) = mirrored {
            for (joint, angle) in far_arm.into_iter().zip(angles) {
                pose.set(joint, angle);
            }
        }
        for pass in 0..config.passes {
            pose = search_position(
                model,
                &pose,
                facing,
                config.search_radius,
                observation,
                &mut self.projection,
                &mut self.evaluator,
            );
            for chain in chains(facing) {
                if chain[0].part().limb_class() == LimbClass::Arm && pass >= config.arm_passes {
                    continue;
                }
                if config.mirror_far_arm && chain == far_arm.as_slice() {
                    if mirrored.is_none() {
                        for joint in far_arm {
                            let (min, max) = joint.motion_range();
                            let twin = joint.opposite();
                            let (sum, n) = self.rhythm.sum(twin);
                            let mean = (PRIOR_FRAMES * self.arm_means[joint.index()] + sum)
                                / (PRIOR_FRAMES + n as f64);
                            pose.set(joint, (2.0 * mean - pose.get(twin)).clamp(min, max));
                        }
                    }
                    continue;
                }
                for &joint in chain {
                    let range = self.window(joint, status);
                    // Algorithm 1 with no iterations scores the start, for the polish.
                    let polished = polished_only(joint) && config.polish_rounds > 0;
                    let iterations = if polished { 0 } else { config.max_iterations };
                    let config = &TrackConfig { max_iterations: iterations, ..*config };
                    let refined = refine_joint(
                        joint,
                        range,
                        model,
                        &mut pose,
                        config,
                        observation,
                        &mut self.projection,
                        &mut self.evaluator,
                    );
                    if chain != far_arm.as_slice() {
                        polish_joint(
                            joint,
                            range,
                            model,
                            &mut pose,
                            refined.score,
                            (config.polish_step, config.polish_rounds),
                            observation,
                            &mut self.projection,
                            &mut self.evaluator,
                        );
                    }
                }
                if let &[shoulder, elbow] = chain
                    && chain != far_arm.as_slice()
                {
                    polish_arm(
                        (shoulder, elbow),
                        model,
                        &mut pose,
                        (config.polish_step, config.polish_rounds),
                        observation,
                        (&mut self.projection, &mut self.evaluator),
                    );
                }
            }
        }
        let score = self.score_fit(&pose, observation);
        let before = self.history.map(|history| history.pose);
        self.history = Some(History { pose, before, centroid });
        Step { pose: Some(pose), score: Some(score), status }
    }
}

/// Whether `joint` is polished only ([`crate::polish`]), without Algorithm 1 before (where the
/// config polishes at all, [`TrackConfig::polish_rounds`]): the ankles. The foot is short, and
/// Eq. (12)'s step `F⊥ / L` over its short projected length overshoots: on real silhouettes,
/// where the shoe is a ragged blob, Algorithm 1 turned the foot to either end of its range,
/// and the polish after it could not bring it back. Measured
/// with both (tracked frames' window on, [`TrackConfig::change_window`]) / polish only: on the
/// real indoor video (600, 640 and 680 px wide) an ankle at its range's end in 28 / 17 % of the
/// passes' frames (without the polish too, 50 %), the wrong foot ahead in 52 / 49 of the 462
/// window frames, the knees' mean second difference 11.4° / 11.0°; on
/// benchmarks/track_accuracy.py's 24 walkers near and far ankle 2.12 / 2.14° and 2.21 /
/// 2.11°, knee 1.27 / 1.14° and 1.36 / 1.49°, hip 0.70 / 0.69° and 0.82 / 0.91°, far shoulder
/// 3.67 / 3.88° (on 72 walkers 3.85 / 3.95°, every other figure lower or within 0.03°); with
/// the fitted model and on segmented silhouettes lower on every figure (segmented: ankles
/// 3.84 / 3.52° and 4.43 / 3.70°); PEF evaluations per frame 429 / 395.
fn polished_only(joint: Joint) -> bool {
    matches!(joint, Joint::AnkleL | Joint::AnkleR)
}

/// The weight of the silhouette's uncovered fraction for `observation`:
/// [`TrackConfig::coverage_weight`], but 0 where the walker is cut by the image's side (the
/// model drawn past the border covers nothing there, and a cut silhouette is no measure of
/// what it should cover; this keeps the comparison defined, no gain was measured from it).
fn coverage_weight(config: &TrackConfig, observation: &Observation) -> f64 {
    if touches_side(observation) { 0.0 } else { config.coverage_weight }
}

/// How well a whole-body `score` explains `observation`, for the choices between whole poses
/// (which key pose to start from, whether a recovery is kept): S plus `weight`
/// ([`TrackConfig::coverage_weight`]) times the fraction of the silhouette the model leaves
/// uncovered. S alone does not count silhouette left unexplained (its region error is the
/// model's share outside the silhouette), so a pose with both legs drawn over one leg scores
/// as well as one that also covers the other.
fn explained(score: &Score, observation: &Observation, weight: f64) -> f64 {
    explains(score.score, score.region_error, score.area, observation, weight)
}

/// [`explained`] from a whole-body S, region error and area; rising with S, so that a lower
/// bound of S gives one of it.
fn explains(score: f64, region_error: f64, area: u64, observation: &Observation, weight: f64) -> f64 {
    let foreground = observation.foreground_area() as f64;
    if weight <= 0.0 || foreground <= 0.0 {
        return score;
    }
    let covered = area as f64 * (1.0 - region_error);
    score + weight * ((foreground - covered) / foreground).max(0.0)
}

/// True when the foreground reaches the image's left or right edge: the walker is entering or
/// leaving, the centroid of what is seen moves unlike the body, and Eq. (8) would mislead, so
/// the position is predicted from its own velocity instead.
fn touches_side(observation: &Observation) -> bool {
    observation.touches_side()
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;

    use super::*;

    /// A whole-body score of `area` model pixels, `outside` of them off the silhouette.
    fn score(area: u64, outside: u64) -> Score {
        let region_error = outside as f64 / area as f64;
        Score {
            score: 0.8 * region_error,
            boundary_error: 0.0,
            region_error,
            force: Vector2::zeros(),
            boundary_force: Vector2::zeros(),
            region_force: Vector2::zeros(),
            boundary_pixels: 0,
            matched_pixels: 0,
            area,
        }
    }

    #[test]
    fn a_tracked_frame_searches_each_joint_within_its_window_of_the_last() {
        let camera = Camera::new(200, 200).unwrap();
        let model = BodyModel::new(150.0, 1.0).unwrap();
        let tracker = |change_window| {
            let config = TrackConfig { change_window, ..TrackConfig::default() };
            let mut tracker = Tracker::new(model.clone(), &camera, config, vec![]).unwrap();
            let mut pose = Pose::standing(100.0, 100.0);
            (pose.angles[Joint::KneeR.index()], pose.angles[Joint::HipL.index()]) = (140.0, 10.0);
            let history = History { pose, before: None, centroid: (100.0, 100.0) };
            tracker.restore(Facing::Right, Some(history), Rhythm::default());
            tracker
        };
        let windowed = tracker(1.0);
        let hip = frame_change(Joint::HipL);
        assert_eq!(windowed.window(Joint::HipL, Status::Tracked), (10.0 - hip, 10.0 + hip));
        // Cut at the end of the motion range (the knee's is −10…150°).
        assert_eq!(
            windowed.window(Joint::KneeR, Status::Tracked),
            (140.0 - frame_change(Joint::KneeR), 150.0)
        );
        // An initialization, a recovery and a tracker without the window search the whole range.
        assert_eq!(windowed.window(Joint::HipL, Status::Initialized), Joint::HipL.motion_range());
        assert_eq!(tracker(0.0).window(Joint::HipL, Status::Tracked), Joint::HipL.motion_range());
    }

    #[test]
    fn the_silhouette_left_uncovered_counts_beside_s() {
        let (width, height) = (20, 10);
        let mask = vec![255u8; width * height]; // 200 silhouette pixels
        let observation = Observation::new(&mask, &vec![0; width * height], width, height, 10.0).unwrap();
        // Both legs over one: half the silhouette explained, none of the model outside it.
        let one_leg = score(100, 0);
        // Both legs where they are, a few model pixels off the silhouette.
        let both_legs = score(200, 10);
        assert!(explained(&one_leg, &observation, 0.0) < explained(&both_legs, &observation, 0.0));
        assert_eq!(explained(&one_leg, &observation, 0.3), 0.3 * 0.5);
        assert!(explained(&both_legs, &observation, 0.3) < explained(&one_leg, &observation, 0.3));
    }
}
