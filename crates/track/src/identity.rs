//! Left and right kept apart through the gait cycle.
//!
//! Where the legs cross, a silhouette cannot tell which is which: drawn the other way round
//! (the near leg's angles given to the far one and the far one's to the near), a pose covers
//! nearly the same pixels, and its S differs only by what depth shows (the near limbs drawn a
//! little larger and in front). Walking can tell: each joint's angle and its velocity are
//! continuous, so where the legs pass each other they go on, each its own way, while a
//! labelling the wrong way round turns both back at once (or jumps, where a fit was started
//! again from the key poses and took the legs the other way round).
//!
//! [`Labeller`] chooses, for each frame of a run, whether its limbs are taken as fitted or
//! exchanged: the labelling of least cost over the whole run (Viterbi's dynamic programming
//! over the two labellings per frame, each state the labelling of two consecutive frames), the
//! cost being each frame's evidence from the image (how much worse S is with the limbs
//! exchanged) and the change of the limbs' angles from frame to frame: the second difference
//! (a change of velocity) and the first (a jump), in degrees. (Taking instead, where a fit
//! was started again from the key poses, the labelling nearer the last frames' was measured
//! and dropped: on `benchmarks/foreign_accuracy.py`'s 24 walks the legs the wrong way round in
//! 31 % of the frames against 14 % without it — the key poses' S mostly chooses right, the
//! drifting fit before it wrong.)

use std::collections::VecDeque;

use gaitrs_body::{Joint, Pose};

/// A pair of limbs whose two sides may be exchanged: their joints, one side's each, from the
/// root; the other side's are their [`Joint::opposite`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limbs {
    /// Hip, knee, ankle.
    Legs,
    /// Shoulder, elbow.
    Arms,
}

impl Limbs {
    /// The left side's joints of the pair.
    pub const fn joints(self) -> &'static [Joint] {
        match self {
            Limbs::Legs => &[Joint::HipL, Joint::KneeL, Joint::AnkleL],
            Limbs::Arms => &[Joint::ShoulderL, Joint::ElbowL],
        }
    }

    /// How much each joint's change counts in the cost, in the order of [`Limbs::joints`]: the
    /// ankle half, its angle fitted to a short foot, noisier than the rest.
    const fn weights(self) -> &'static [f64] {
        match self {
            Limbs::Legs => &[1.0, 1.0, 0.5],
            Limbs::Arms => &[1.0, 1.0],
        }
    }
}

/// `pose` with the two sides of `limbs` exchanged.
pub fn exchanged(pose: &Pose, limbs: Limbs) -> Pose {
    let mut out = *pose;
    for &joint in limbs.joints() {
        out.set(joint, pose.get(joint.opposite()));
        out.set(joint.opposite(), pose.get(joint));
    }
    out
}

/// The weighted sum of `|a − b|` over both sides' joints of `limbs`.
fn distance(a: &Pose, b: &Pose, limbs: Limbs) -> f64 {
    let mut sum = 0.0;
    for (&joint, weight) in limbs.joints().iter().zip(limbs.weights()) {
        sum += weight
            * ((a.get(joint) - b.get(joint)).abs()
                + (a.get(joint.opposite()) - b.get(joint.opposite())).abs());
    }
    sum
}

/// The constants of [`Labeller`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelConfig {
    /// Degrees of angle change that one unit of S's rise on exchanging the limbs counts as.
    pub evidence_weight: f64,
    /// How much a jump (first difference) counts beside a change of velocity (second).
    pub jump_weight: f64,
    /// Frames after which a frame's labelling is decided (the best path then traced back).
    pub lag: usize,
}

impl Default for LabelConfig {
    fn default() -> LabelConfig {
        LabelConfig { evidence_weight: 1000.0, jump_weight: 4.0, lag: 25 }
    }
}

/// A state: the labelling of the frame before and of this one (bit 1 and bit 0, 1 = exchanged).
type State = usize;

const STATES: usize = 4;

/// The frame before's labelling in `state`, and this frame's.
const fn labels(state: State) -> (bool, bool) {
    (state & 2 != 0, state & 1 != 0)
}

/// The labelling of least cost of one run of frames, decided [`LabelConfig::lag`] frames
/// behind the last one given (a fixed-lag Viterbi): memory stays bounded however long the run.
#[derive(Debug, Clone)]
pub struct Labeller {
    limbs: Limbs,
    config: LabelConfig,
    /// The frames held, oldest first: each labelling's limb angles (as fitted, exchanged).
    frames: VecDeque<[Pose; 2]>,
    /// Per frame held after the first: for each state, the best state of the frame before.
    back: VecDeque<[State; STATES]>,
    /// The cost of the best path into each state at the last frame.
    cost: [f64; STATES],
    /// Labellings decided but not yet taken by [`Labeller::decided`].
    ready: Vec<bool>,
}

impl Labeller {
    /// A labeller of `limbs` for a new run.
    pub fn new(limbs: Limbs, config: LabelConfig) -> Labeller {
        Labeller {
            limbs,
            config,
            frames: VecDeque::new(),
            back: VecDeque::new(),
            cost: [0.0; STATES],
            ready: vec![],
        }
    }

    /// Takes the next frame's pose and how much S rises when its limbs are exchanged
    /// (`S(exchanged) − S(as fitted)`, 0 where unknown).
    pub fn push(&mut self, pose: &Pose, evidence: f64) {
        let both = [*pose, exchanged(pose, self.limbs)];
        let unary = |label: bool| if label { self.config.evidence_weight * evidence } else { 0.0 };
        let mut next = [f64::INFINITY; STATES];
        let mut back = [0; STATES];
        match self.frames.len() {
            0 => {
                // The first frame: states whose "frame before" bit is 0 stand for it alone.
                next[0] = unary(false);
                next[1] = unary(true);
            }
            1 => {
                let last = self.frames[0];
                for state in 0..STATES {
                    let (before, now) = labels(state);
                    let from = usize::from(before);
                    next[state] =
                        self.cost[from] + unary(now) + self.jump(&last[from], &both[usize::from(now)]);
                    back[state] = from;
                }
            }
            n => {
                let (older, last) = (self.frames[n - 2], self.frames[n - 1]);
                for state in 0..STATES {
                    let (before, now) = labels(state);
                    let (b, c) = (&last[usize::from(before)], &both[usize::from(now)]);
                    for from in (0..STATES).filter(|&s| labels(s).1 == before) {
                        let a = &older[usize::from(labels(from).0)];
                        let total = self.cost[from] + unary(now) + self.change(a, b, c);
                        if total < next[state] {
                            (next[state], back[state]) = (total, from);
                        }
                    }
                }
            }
        }
        if !self.frames.is_empty() {
            self.back.push_back(back);
        }
        self.frames.push_back(both);
        self.cost = next;
        if self.frames.len() > self.config.lag.max(1) {
            self.decide_oldest();
        }
    }

    /// Decides the oldest frame held by the best path, and drops every path that labels it
    /// otherwise: the decisions taken stay those of one path (without it, two labellings of
    /// the whole run that the image cannot tell apart could take turns being best).
    fn decide_oldest(&mut self) {
        let oldest = |labeller: &Labeller, state: State| labeller.path_into(state)[0];
        let decided = oldest(self, self.best_state());
        for state in 0..STATES {
            if self.cost[state].is_finite() && oldest(self, state) != decided {
                self.cost[state] = f64::INFINITY;
            }
        }
        self.ready.push(decided);
        self.frames.pop_front();
        self.back.pop_front();
    }

    /// The labellings decided since the last call, in frame order (true = exchanged).
    pub fn decided(&mut self) -> Vec<bool> {
        std::mem::take(&mut self.ready)
    }

    /// At the run's end: the labellings of every frame not yet decided, in order.
    pub fn finish(&mut self) -> Vec<bool> {
        let mut out = self.decided();
        if !self.frames.is_empty() {
            out.extend(self.best_path());
        }
        self.frames.clear();
        self.back.clear();
        out
    }

    /// The last frame's state of least cost (ties to the labelling as fitted).
    fn best_state(&self) -> State {
        (0..STATES).fold(0, |best, s| if self.cost[s] < self.cost[best] { s } else { best })
    }

    /// The labelling of each frame held on the best path into the last frame's best state.
    fn best_path(&self) -> Vec<bool> {
        self.path_into(self.best_state())
    }

    /// The labelling of each frame held on the best path into `state` at the last frame.
    fn path_into(&self, mut state: State) -> Vec<bool> {
        let mut path = vec![labels(state).1];
        for back in self.back.iter().rev() {
            state = back[state];
            path.push(labels(state).1);
        }
        if self.frames.len() == 1 {
            path.truncate(1);
        }
        path.reverse();
        path
    }

    /// The cost of a jump from `a` to `b`.
    fn jump(&self, a: &Pose, b: &Pose) -> f64 {
        self.config.jump_weight * distance(a, b, self.limbs)
    }

    /// The cost of going `a`, `b`, `c` in three frames: the change of velocity and the jump.
    fn change(&self, a: &Pose, b: &Pose, c: &Pose) -> f64 {
        let mut sum = 0.0;
        for (&joint, weight) in self.limbs.joints().iter().zip(self.limbs.weights()) {
            for j in [joint, joint.opposite()] {
                sum += weight * (c.get(j) - 2.0 * b.get(j) + a.get(j)).abs();
            }
        }
        sum + self.jump(b, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A walk's legs: hips in anti-phase, knees flexing in swing, `frames` at 25 frames/s.
    fn walk(frames: usize) -> Vec<Pose> {
        (0..frames)
            .map(|i| {
                let phase = std::f64::consts::TAU * i as f64 / 28.0;
                let mut pose = Pose::standing(100.0, 100.0);
                pose.set(Joint::HipL, 5.0 + 22.0 * phase.sin());
                pose.set(Joint::HipR, 5.0 - 22.0 * phase.sin());
                pose.set(Joint::KneeL, 30.0 + 28.0 * (phase + 0.9).sin());
                pose.set(Joint::KneeR, 30.0 - 28.0 * (phase + 0.9).sin());
                pose.set(Joint::ShoulderL, -12.0 * phase.sin());
                pose.set(Joint::ShoulderR, 12.0 * phase.sin());
                pose
            })
            .collect()
    }

    fn label(poses: &[Pose], evidence: &[f64], lag: usize) -> Vec<bool> {
        let mut labeller = Labeller::new(Limbs::Legs, LabelConfig { lag, ..LabelConfig::default() });
        let mut out = vec![];
        for (pose, &e) in poses.iter().zip(evidence) {
            labeller.push(pose, e);
            out.extend(labeller.decided());
        }
        out.extend(labeller.finish());
        out
    }

    #[test]
    fn exchanging_twice_gives_the_pose_back() {
        let pose = walk(7)[6];
        assert_eq!(exchanged(&exchanged(&pose, Limbs::Legs), Limbs::Legs), pose);
        assert_eq!(exchanged(&pose, Limbs::Arms).get(Joint::ShoulderL), pose.get(Joint::ShoulderR));
        assert_eq!(exchanged(&pose, Limbs::Arms).get(Joint::HipL), pose.get(Joint::HipL));
    }

    #[test]
    fn frames_fitted_the_wrong_way_round_are_put_back() {
        let truth = walk(90);
        // Runs exchanged as a tracker started again from the key poses gives them, and one frame.
        let wrong = |i: usize| (20..31).contains(&i) || (50..66).contains(&i) || i == 75;
        let fitted: Vec<Pose> = truth
            .iter()
            .enumerate()
            .map(|(i, p)| if wrong(i) { exchanged(p, Limbs::Legs) } else { *p })
            .collect();
        for lag in [1, 5, 100] {
            let labelling = label(&fitted, &vec![0.0; 90], lag.max(8));
            let expected: Vec<bool> = (0..90).map(wrong).collect();
            assert_eq!(labelling, expected, "lag {lag}");
        }
    }

    #[test]
    fn a_tracker_that_turns_both_legs_back_where_they_cross_is_put_right() {
        // The fit keeps the leg in front as the near one: each crossing turns both back.
        let truth = walk(90);
        let fitted: Vec<Pose> = truth
            .iter()
            .map(|p| if p.get(Joint::HipR) > p.get(Joint::HipL) { exchanged(p, Limbs::Legs) } else { *p })
            .collect();
        let labelling = label(&fitted, &vec![0.0; 90], 100);
        let put_right: Vec<Pose> = fitted
            .iter()
            .zip(&labelling)
            .map(|(p, &x)| if x { exchanged(p, Limbs::Legs) } else { *p })
            .collect();
        // Either labelling of the whole run is as smooth, and nothing here tells them apart:
        // one of them, throughout.
        let wrong = put_right.iter().zip(&truth).filter(|(a, b)| a != b).count();
        assert!(wrong == 0 || wrong == 90, "{wrong} frames wrong: {labelling:?}");
    }

    #[test]
    fn the_image_decides_the_run_as_a_whole() {
        let truth = walk(60);
        let fitted: Vec<Pose> = truth.iter().map(|p| exchanged(p, Limbs::Legs)).collect();
        // A small S rise for the right labelling in every frame: the whole run is exchanged.
        let labelling = label(&fitted, &vec![-0.001; 60], 100);
        assert!(labelling.iter().all(|&x| x));
    }
}
