//! The hierarchical search frame by frame: predict, search the global position, refine each
//! joint along each chain from the root (Sec. 5).

use gaitrs_body::{BodyModel, Camera, Facing, JOINT_COUNT, Joint, Pose, Projection, floor};
use gaitrs_pef::{Evaluator, Observation};

use crate::config::{ConfigError, TrackConfig};
use crate::position::{predict_position, search_position};
use crate::refine::refine_joint;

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
        Ok(Tracker {
            model,
            key_poses,
            config,
            facing: Facing::Right,
            projection: Projection::new(camera),
            evaluator,
            history: None,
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

    /// What the next frame is predicted from: the facing and the last frames, `None` when the
    /// next frame will be initialized. With [`Tracker::restore`] a long job can be split.
    pub fn state(&self) -> (Facing, Option<History>) {
        (self.facing, self.history)
    }

    /// Continues from a [`Tracker::state`].
    pub fn restore(&mut self, facing: Facing, history: Option<History>) {
        (self.facing, self.history) = (facing, history);
    }

    /// Starts from a known pose and facing in `observation`: refines it and takes it as the
    /// first tracked frame.
    pub fn start(&mut self, pose: Pose, facing: Facing, observation: &Observation) -> Step {
        self.facing = facing;
        self.history = None;
        match observation.foreground_centroid() {
            None => Step { pose: None, score: None, status: Status::NoPerson },
            Some(centroid) => self.fit(pose, centroid, observation, Status::Started),
        }
    }

    /// Initializes from `key_poses` (Sec. 5.3): each is placed at the foreground's centroid,
    /// standing on its lowest row, in both facings; the one with the least whole-body S is
    /// refined by the hierarchical search and becomes the first tracked frame.
    pub fn initialize(&mut self, observation: &Observation) -> Step {
        let (Some(centroid), Some((_, bottom))) =
            (observation.foreground_centroid(), observation.foreground_rows())
        else {
            self.history = None;
            return Step { pose: None, score: None, status: Status::NoPerson };
        };
        let camera = *self.projection.camera();
        let mut best: Option<(f64, Pose, Facing)> = None;
        for facing in Facing::BOTH {
            for angles in &self.key_poses {
                let mut pose = Pose { x: centroid.0, y: 0.0, angles: *angles };
                pose.y = floor::pose_y_on_floor(&self.model, &pose, &camera, bottom as f64);
                self.projection.draw(&self.model, &pose, facing);
                self.evaluator.load(&self.projection);
                let score = self.evaluator.body(observation, &self.projection, (0, 0)).score;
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

    /// Tracks the next frame: Eq. (8) and (9) predict, the position is searched and each joint
    /// refined. The first frame with a person, and a frame whose S passes the failure
    /// threshold, are initialized from the key poses (for a failure, only if that fits better).
    pub fn step(&mut self, observation: &Observation) -> Step {
        let Some(centroid) = observation.foreground_centroid() else {
            self.history = None;
            return Step { pose: None, score: None, status: Status::NoPerson };
        };
        let Some(history) = self.history else {
            return self.initialize(observation);
        };
        let tracked = self.track(history, centroid, observation);
        if tracked.score.is_some_and(|s| s <= self.config.failure_score) {
            return tracked;
        }
        let (facing, kept) = (self.facing, self.history);
        let recovered = self.initialize(observation);
        if recovered.score < tracked.score {
            Step { status: Status::Recovered, ..recovered }
        } else {
            (self.facing, self.history) = (facing, kept);
            tracked
        }
    }

    /// One frame tracked from `history`.
    fn track(&mut self, history: History, centroid: (f64, f64), observation: &Observation) -> Step {
        let mut predicted = history.pose;
        (predicted.x, predicted.y) =
            predict_position((history.pose.x, history.pose.y), history.centroid, centroid);
        if let Some(before) = history.before {
            for joint in Joint::ALL {
                let (min, max) = joint.motion_range();
                let rate = history.pose.get(joint) - before.get(joint);
                predicted.set(joint, (history.pose.get(joint) + rate).clamp(min, max));
            }
        }
        self.fit(predicted, centroid, observation, Status::Tracked)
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
        let mut pose = predicted;
        for _ in 0..config.passes {
            (pose, _) = search_position(
                model,
                &pose,
                facing,
                config.search_radius,
                observation,
                &mut self.projection,
                &mut self.evaluator,
            );
            for chain in chains(facing) {
                for &joint in chain {
                    refine_joint(
                        joint,
                        model,
                        &mut pose,
                        config,
                        observation,
                        &mut self.projection,
                        &mut self.evaluator,
                    );
                }
            }
        }
        self.projection.draw(model, &pose, facing);
        self.evaluator.load(&self.projection);
        let score = self.evaluator.body(observation, &self.projection, (0, 0)).score;
        let before = self.history.map(|history| history.pose);
        self.history = Some(History { pose, before, centroid });
        Step { pose: Some(pose), score: Some(score), status }
    }
}
