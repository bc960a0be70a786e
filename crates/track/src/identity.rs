//! Left and right kept apart through the gait cycle.
//!
//! Where the legs cross, a silhouette cannot tell which is which: drawn the other way round
//! (the near leg's angles given to the far one and the far one's to the near), a pose covers
//! nearly the same pixels, and its S differs only by what depth shows (the near limbs drawn a
//! little larger and in front). Walking can tell, for walking is a cycle: the legs go through
//! the same sequence of angles half a cycle apart, and its phase advances frame by frame at the
//! walker's cadence, forward (or backward, walking backward), never jumping. A fit that took
//! the legs the wrong way round from some frame on, where they crossed or where it was started
//! again from the key poses, reads as the phase jumping half a cycle there.
//!
//! [`Labeller`] chooses, for each frame of a run, whether its legs are taken as fitted or
//! exchanged, by Viterbi's dynamic programming over a hidden gait phase: each state a phase of
//! a mean gait cycle ([`GaitPrior`], learned from real recordings), a labelling and a direction
//! of travel through the cycle. A state's cost is how far the labelled legs' hip and knee angles
//! are from the cycle's at its phase, plus the image's evidence for the labelling (how much
//! worse S is with the legs exchanged); a step's, how far the phase advances against the usual
//! one to two bins a frame, a change of labelling and a change of direction. The two labellings
//! of a whole run that the phase cannot tell apart (the cycle half a cycle on, the legs
//! exchanged) are told apart by the evidence summed over the run.
//!
//! Measured on `benchmarks/foreign_accuracy.py`'s 24 walks (true masks), the legs the wrong way
//! round in 14.1 % of the frames as fitted; with a labelling by the angles' smoothness and the
//! evidence (this module's first form) 6.9 %; with the phase, 25 frames behind, 1.2 % (from
//! video 7.6 % against 13.2 %). Offline over whole runs the walks moved by CMU's recordings,
//! whose cycles the prior does not hold, gave 1.2–1.8 %. The constants: docs/accuracy.md.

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

/// The joints the phase is read from, in the order of a [`GaitPrior`]'s rows.
pub const PHASE_JOINTS: [Joint; 4] = [Joint::HipL, Joint::KneeL, Joint::HipR, Joint::KneeR];

/// A mean gait cycle: the hip and knee angles of both legs ([`PHASE_JOINTS`], degrees) at
/// evenly spaced phases over one cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitPrior {
    cycle: Vec<[f64; 4]>,
}

impl GaitPrior {
    /// A prior of `cycle`'s phases (at least 8, every angle finite), `None` otherwise.
    pub fn new(cycle: Vec<[f64; 4]>) -> Option<GaitPrior> {
        (cycle.len() >= 8 && cycle.iter().flatten().all(|v| v.is_finite())).then_some(GaitPrior { cycle })
    }

    /// How many phases it holds.
    pub fn phases(&self) -> usize {
        self.cycle.len()
    }
}

/// The constants of [`Labeller`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelConfig {
    /// Degrees of the angles' distance from the cycle that one unit of S's rise on exchanging
    /// the legs counts as.
    pub evidence_weight: f64,
    /// How much a degree of the angles' distance from the cycle counts.
    pub observation_weight: f64,
    /// The cost of the labelling changing from one frame to the next.
    pub flip_cost: f64,
    /// The cost of the phase's direction changing (the walker turning to walk backward).
    pub turn_cost: f64,
    /// The cost of the phase advancing 0, 1, 2 or 3 phases in a frame.
    pub advance_costs: [f64; 4],
    /// Frames after which a frame's labelling is decided (the best path then traced back).
    pub lag: usize,
}

impl Default for LabelConfig {
    fn default() -> LabelConfig {
        LabelConfig {
            evidence_weight: 200.0,
            observation_weight: 1.0,
            flip_cost: 5.0,
            turn_cost: 20.0,
            advance_costs: [2.0, 0.0, 0.0, 2.0],
            lag: 25,
        }
    }
}

/// The labelling of least cost of one run of frames, decided [`LabelConfig::lag`] frames
/// behind the last one given (a fixed-lag Viterbi): memory stays bounded however long the run.
#[derive(Debug, Clone)]
pub struct Labeller {
    prior: GaitPrior,
    config: LabelConfig,
    /// Per frame held after the first: for each state, the best state of the frame before.
    back: VecDeque<Vec<u32>>,
    /// The cost of the best path into each state at the last frame (`None` before the first).
    cost: Option<Vec<f64>>,
    /// Frames held.
    held: usize,
    /// Labellings decided but not yet taken by [`Labeller::decided`].
    ready: Vec<bool>,
}

/// A state's index: phase, labelling (exchanged or not), direction (forward or not).
fn state(phase: usize, exchanged: bool, forward: bool, phases: usize) -> usize {
    (usize::from(exchanged) * 2 + usize::from(forward)) * phases + phase
}

/// A state's labelling.
fn exchanged_in(state: usize, phases: usize) -> bool {
    state / phases >= 2
}

impl Labeller {
    /// A labeller of the legs for a new run, reading the phase against `prior`.
    pub fn new(prior: GaitPrior, config: LabelConfig) -> Labeller {
        Labeller { prior, config, back: VecDeque::new(), cost: None, held: 0, ready: vec![] }
    }

    /// Takes the next frame's pose, how much S rises when its legs are exchanged
    /// (`S(exchanged) − S(as fitted)`, 0 where unknown) and which way the walker travels
    /// through the cycle: `Some(true)` forward (moving the way she faces), `Some(false)`
    /// backward, `None` where her motion does not say (standing, turning). The angles alone
    /// cannot tell walking backward from walking forward with the legs exchanged (time reversed,
    /// the hips' cycle is the legs' exchanged), so the way she moves decides it.
    pub fn push(&mut self, pose: &Pose, evidence: f64, travel: Option<bool>) {
        let phases = self.prior.phases();
        let observed = [PHASE_JOINTS.map(|j| pose.get(j)), PHASE_JOINTS.map(|j| pose.get(j.opposite()))];
        let c = self.config;
        let unary = |s: usize| {
            if travel.is_some_and(|forward| forward != ((s / phases) % 2 == 1)) {
                return f64::INFINITY;
            }
            let (phase, exchanged) = (s % phases, exchanged_in(s, phases));
            let angles = &observed[usize::from(exchanged)];
            let distance: f64 = angles.iter().zip(&self.prior.cycle[phase]).map(|(a, b)| (a - b).abs()).sum();
            c.observation_weight * distance + if exchanged { c.evidence_weight * evidence } else { 0.0 }
        };
        let count = 4 * phases;
        let Some(cost) = &self.cost else {
            self.cost = Some((0..count).map(unary).collect());
            self.held = 1;
            return;
        };
        let mut next = vec![f64::INFINITY; count];
        let mut back = vec![0u32; count];
        for to in 0..count {
            let (phase, exchanged, forward) = (to % phases, exchanged_in(to, phases), (to / phases) % 2 == 1);
            for (advance, &step) in c.advance_costs.iter().enumerate() {
                let from_phase = if forward {
                    (phase + phases - advance % phases) % phases
                } else {
                    (phase + advance) % phases
                };
                for was_exchanged in [false, true] {
                    for was_forward in [false, true] {
                        let from = state(from_phase, was_exchanged, was_forward, phases);
                        let total = cost[from]
                            + step
                            + if was_exchanged != exchanged { c.flip_cost } else { 0.0 }
                            + if was_forward != forward { c.turn_cost } else { 0.0 };
                        if total < next[to] {
                            (next[to], back[to]) = (total, from as u32);
                        }
                    }
                }
            }
            next[to] += unary(to);
        }
        self.cost = Some(next);
        self.back.push_back(back);
        self.held += 1;
        if self.held > c.lag.max(1) {
            self.decide_oldest();
        }
    }

    /// Decides the oldest frame held by the best path, and drops every path that labels it
    /// otherwise: the decisions taken stay those of one path (without it, two labellings of
    /// the whole run that the phase cannot tell apart could take turns being best).
    fn decide_oldest(&mut self) {
        let phases = self.prior.phases();
        let origins = self.origins();
        let best = self.best_state();
        let decided = exchanged_in(origins[best], phases);
        if let Some(cost) = self.cost.as_mut() {
            for (c, &origin) in cost.iter_mut().zip(&origins) {
                if exchanged_in(origin, phases) != decided {
                    *c = f64::INFINITY;
                }
            }
        }
        self.ready.push(decided);
        self.back.pop_front();
        self.held -= 1;
    }

    /// For each state at the last frame, the state its best path starts from at the oldest
    /// frame held.
    fn origins(&self) -> Vec<usize> {
        let count = 4 * self.prior.phases();
        let mut origins: Vec<usize> = (0..count).collect();
        for back in self.back.iter().rev() {
            for origin in &mut origins {
                *origin = back[*origin] as usize;
            }
        }
        origins
    }

    /// The labellings decided since the last call, in frame order (true = exchanged).
    pub fn decided(&mut self) -> Vec<bool> {
        std::mem::take(&mut self.ready)
    }

    /// At the run's end: the labellings of every frame not yet decided, in order; the labeller
    /// is then ready for a new run.
    pub fn finish(&mut self) -> Vec<bool> {
        let mut out = self.decided();
        if self.cost.is_some() {
            let phases = self.prior.phases();
            let mut state = self.best_state();
            let mut path = vec![exchanged_in(state, phases)];
            for back in self.back.iter().rev() {
                state = back[state] as usize;
                path.push(exchanged_in(state, phases));
            }
            path.reverse();
            out.extend(path);
        }
        (self.cost, self.held) = (None, 0);
        self.back.clear();
        out
    }

    /// The last frame's state of least cost (ties to the first).
    fn best_state(&self) -> usize {
        let cost = self.cost.as_deref().unwrap_or(&[]);
        (0..cost.len()).fold(0, |best, s| if cost[s] < cost[best] { s } else { best })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PHASES: usize = 40;

    /// A walker's hips and knees at phase `p` (cycles): hips in anti-phase, the knee flexing in
    /// swing, the left leg half a cycle after the right.
    fn legs(p: f64) -> [f64; 4] {
        let leg = |p: f64| {
            let angle = std::f64::consts::TAU * p;
            [8.0 + 22.0 * angle.cos(), 25.0 + 25.0 * (angle - 2.2).cos()]
        };
        let (right, left) = (leg(p), leg(p + 0.5));
        [left[0], left[1], right[0], right[1]]
    }

    fn prior() -> GaitPrior {
        GaitPrior::new((0..PHASES).map(|i| legs(i as f64 / PHASES as f64)).collect()).unwrap()
    }

    /// `frames` of a walk at 1.4 phases a frame, its legs offset from the prior's by a few
    /// degrees (another walker), forward or backward through the cycle.
    fn walk(frames: usize, forward: bool) -> Vec<Pose> {
        (0..frames)
            .map(|i| {
                let p = 0.13 + if forward { 1.0 } else { -1.0 } * 1.4 * i as f64 / PHASES as f64;
                let mut pose = Pose::standing(100.0, 100.0);
                for (joint, angle) in PHASE_JOINTS.iter().zip(legs(p)) {
                    pose.set(*joint, angle + 4.0);
                }
                pose
            })
            .collect()
    }

    fn label(poses: &[Pose], evidence: f64, lag: usize) -> Vec<bool> {
        let mut labeller = Labeller::new(prior(), LabelConfig { lag, ..LabelConfig::default() });
        let mut out = vec![];
        for pose in poses {
            labeller.push(pose, evidence, None);
            out.extend(labeller.decided());
        }
        out.extend(labeller.finish());
        out
    }

    #[test]
    fn exchanging_twice_gives_the_pose_back() {
        let pose = walk(7, true)[6];
        assert_eq!(exchanged(&exchanged(&pose, Limbs::Legs), Limbs::Legs), pose);
        assert_eq!(exchanged(&pose, Limbs::Arms).get(Joint::ShoulderL), pose.get(Joint::ShoulderR));
        assert_eq!(exchanged(&pose, Limbs::Arms).get(Joint::HipL), pose.get(Joint::HipL));
    }

    #[test]
    fn frames_fitted_the_wrong_way_round_are_put_back_forward_and_backward() {
        for forward in [true, false] {
            let truth = walk(90, forward);
            let wrong = |i: usize| (20..31).contains(&i) || (50..66).contains(&i) || i == 75;
            let fitted: Vec<Pose> = truth
                .iter()
                .enumerate()
                .map(|(i, p)| if wrong(i) { exchanged(p, Limbs::Legs) } else { *p })
                .collect();
            // a little evidence for the labelling as fitted, as a fit biased toward itself gives
            for lag in [8, 25, 100] {
                let labelling = label(&fitted, 0.01, lag);
                let expected: Vec<bool> = (0..90).map(wrong).collect();
                assert_eq!(labelling, expected, "forward {forward}, lag {lag}");
            }
        }
    }

    #[test]
    fn the_image_decides_the_run_as_a_whole() {
        let fitted: Vec<Pose> = walk(60, true).iter().map(|p| exchanged(p, Limbs::Legs)).collect();
        // exchanged throughout: the phase alone cannot tell; a small S rise for the right
        // labelling in every frame puts the whole run back
        assert!(label(&fitted, -0.02, 25).iter().all(|&x| x));
        assert!(label(&fitted, 0.02, 25).iter().all(|&x| !x));
    }

    #[test]
    fn a_prior_needs_phases_and_finite_angles() {
        assert!(GaitPrior::new(vec![[0.0; 4]; 7]).is_none());
        assert!(GaitPrior::new(vec![[f64::NAN, 0.0, 0.0, 0.0]; 40]).is_none());
        assert_eq!(prior().phases(), PHASES);
    }
}
