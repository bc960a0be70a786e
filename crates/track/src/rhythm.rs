//! The walker's rhythm: walking is periodic and the two sides move half a cycle apart, so a
//! limb the camera cannot see does now what its visible twin did half a cycle ago.
//!
//! The far arm is mostly hidden behind the torso (the paper loses it, Sec. 6.5). From the poses
//! of the last frames, [`Rhythm::half_period`] finds half the gait cycle as the lag at which
//! the difference of the hip angles, `hip_l − hip_r`, best anti-correlates with itself (it
//! changes sign every half cycle); [`Rhythm::mirrored`] gives a joint's angle as the other
//! side's was that long ago. Until a whole cycle has been seen, the far arm is the near one
//! mirrored about the key poses' mean angle (the two swing in anti-phase). The tracker's
//! [`crate::TrackConfig::mirror_far_arm`] turns this on; benchmarks/track_accuracy.py measures
//! it against Algorithm 1 on the far arm.

use std::collections::VecDeque;

use gaitrs_body::{Facing, Joint, Pose};

/// Frames held: two gait cycles of 1.3 s at 60 frames/s.
pub const CAPACITY: usize = 160;

/// The shortest half cycle looked for, frames.
const SHORTEST_HALF: usize = 4;

/// How anti-correlated the hip difference must be at the half period for it to count.
const ANTI_CORRELATION: f64 = -0.6;

/// How many of the last frames' scores [`Rhythm::typical_score`] takes the median of: a gait
/// cycle at 25 frames/s.
pub const SCORE_WINDOW: usize = 25;

/// The fewest scores [`Rhythm::typical_score`] gives a median of.
pub const FEWEST_SCORES: usize = 5;

/// The poses of the last consecutive frames with the walker, oldest first, all in one facing,
/// with their whole-body S.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rhythm {
    facing: Option<Facing>,
    poses: VecDeque<Pose>,
    scores: VecDeque<f64>,
}

impl Rhythm {
    /// A rhythm from `frames` (pose and S) of consecutive frames in `facing`, oldest first (the
    /// last [`CAPACITY`] kept).
    pub fn from_frames(facing: Facing, frames: impl IntoIterator<Item = (Pose, f64)>) -> Rhythm {
        let mut rhythm = Rhythm::default();
        for (pose, score) in frames {
            rhythm.push(pose, score, facing);
        }
        rhythm
    }

    /// The facing of the poses held, `None` when none are.
    pub fn facing(&self) -> Option<Facing> {
        self.facing
    }

    /// The frames held, pose and S, oldest first.
    pub fn frames(&self) -> impl Iterator<Item = (&Pose, f64)> {
        self.poses.iter().zip(self.scores.iter().copied())
    }

    /// Adds the latest frame's pose and S; a new facing (the walker turned) starts the rhythm
    /// anew.
    pub fn push(&mut self, pose: Pose, score: f64, facing: Facing) {
        if self.facing != Some(facing) {
            self.clear();
            self.facing = Some(facing);
        }
        if self.poses.len() == CAPACITY {
            self.poses.pop_front();
            self.scores.pop_front();
        }
        self.poses.push_back(pose);
        self.scores.push_back(score);
    }

    /// The median S of the last frames (up to [`SCORE_WINDOW`]), `None` before
    /// [`FEWEST_SCORES`]: how well this walker in this video is usually fitted.
    pub fn typical_score(&self) -> Option<f64> {
        let n = self.scores.len().min(SCORE_WINDOW);
        if n < FEWEST_SCORES {
            return None;
        }
        let mut last = [0.0; SCORE_WINDOW];
        for (slot, &score) in last.iter_mut().zip(self.scores.iter().skip(self.scores.len() - n)) {
            *slot = score;
        }
        let last = &mut last[..n];
        last.sort_by(f64::total_cmp);
        Some(if n % 2 == 1 { last[n / 2] } else { 0.5 * (last[n / 2 - 1] + last[n / 2]) })
    }

    /// The sum of `joint`'s angles over the poses held, and their number.
    pub fn sum(&self, joint: Joint) -> (f64, usize) {
        (self.poses.iter().map(|pose| pose.get(joint)).sum(), self.poses.len())
    }

    /// Forgets every pose: the walker was lost.
    pub fn clear(&mut self) {
        self.poses.clear();
        self.scores.clear();
        self.facing = None;
    }

    /// `joints`' angles in the coming frame in `facing`, each as [`Rhythm::mirrored`] gives it
    /// at [`Rhythm::half_period`] and clamped to its motion range; `None` unless all are known.
    pub fn mirror<const N: usize>(&self, joints: [Joint; N], facing: Facing) -> Option<[f64; N]> {
        if self.facing != Some(facing) {
            return None;
        }
        let half = self.half_period()?;
        let mut angles = [0.0; N];
        for (angle, joint) in angles.iter_mut().zip(joints) {
            let (min, max) = joint.motion_range();
            *angle = self.mirrored(joint, half)?.clamp(min, max);
        }
        Some(angles)
    }

    /// Half the gait cycle in frames (fractional), `None` until the frames held show one:
    /// at least a whole cycle, with the hip difference anti-correlated at the lag found.
    pub fn half_period(&self) -> Option<f64> {
        let n = self.poses.len();
        let mean = self.poses.iter().map(hip_difference).sum::<f64>() / n.max(1) as f64;
        let mut d = [0.0; CAPACITY];
        for (d, pose) in d.iter_mut().zip(&self.poses) {
            *d = hip_difference(pose) - mean;
        }
        let correlation = |lag: usize| {
            let (mut cross, mut early, mut late) = (0.0, 0.0, 0.0);
            for t in lag..n {
                cross += d[t] * d[t - lag];
                early += d[t - lag] * d[t - lag];
                late += d[t] * d[t];
            }
            if early * late > 0.0 { cross / (early * late).sqrt() } else { 0.0 }
        };
        let longest = n / 2;
        if longest < SHORTEST_HALF + 1 {
            return None;
        }
        let mut values = [0.0; CAPACITY / 2 + 1];
        for (lag, value) in values.iter_mut().enumerate().take(longest + 1) {
            *value = correlation(lag);
        }
        let lag = (SHORTEST_HALF..longest).min_by(|&a, &b| values[a].total_cmp(&values[b]))?;
        let (before, at, after) = (values[lag - 1], values[lag], values[lag + 1]);
        // A least correlation at either end of the lags looked at is no half cycle.
        if at > ANTI_CORRELATION || lag <= SHORTEST_HALF || at >= after {
            return None;
        }
        let curvature = before - 2.0 * at + after;
        let offset =
            if curvature > 0.0 { (0.5 * (before - after) / curvature).clamp(-0.5, 0.5) } else { 0.0 };
        Some(lag as f64 + offset)
    }

    /// `joint`'s angle in the coming frame as its [`Joint::opposite`] was `half` frames before
    /// (interpolated between frames), `None` when that is not held.
    pub fn mirrored(&self, joint: Joint, half: f64) -> Option<f64> {
        self.back(joint.opposite(), half)
    }

    /// `joint`'s angle in the coming frame as it was itself a whole cycle before, two
    /// [`Rhythm::half_period`]s back in `facing`; `None` until a cycle is known.
    pub fn repeated(&self, joint: Joint, facing: Facing) -> Option<f64> {
        if self.facing != Some(facing) {
            return None;
        }
        self.back(joint, 2.0 * self.half_period()?)
    }

    /// `joint`'s angle `lag` frames before the coming frame (interpolated between frames),
    /// `None` when that is not held.
    fn back(&self, joint: Joint, lag: f64) -> Option<f64> {
        let n = self.poses.len() as f64;
        let at = n - lag;
        if !(lag >= 1.0 && at >= 0.0) {
            return None;
        }
        let (i, fraction) = (at.floor() as usize, at.fract());
        let angle = |i: usize| self.poses.get(i).map(|p| p.get(joint));
        match (angle(i), angle(i + 1)) {
            (Some(a), Some(b)) => Some(a + (b - a) * fraction),
            (Some(a), None) => Some(a),
            _ => None,
        }
    }
}

/// `hip_l − hip_r`, degrees.
fn hip_difference(pose: &Pose) -> f64 {
    pose.get(Joint::HipL) - pose.get(Joint::HipR)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A walk whose sides are sinusoids half a cycle apart, `period` frames long.
    fn walk(period: f64, frames: usize) -> Rhythm {
        Rhythm::from_frames(
            Facing::Right,
            (0..frames).map(|t| {
                let phase = std::f64::consts::TAU * t as f64 / period;
                let mut pose = Pose::standing(0.0, 0.0);
                pose.set(Joint::HipL, 10.0 + 25.0 * phase.sin());
                pose.set(Joint::HipR, 10.0 - 25.0 * phase.sin());
                pose.set(Joint::ShoulderL, 5.0 - 20.0 * phase.sin());
                pose.set(Joint::ShoulderR, 5.0 + 20.0 * phase.sin());
                (pose, 0.01)
            }),
        )
    }

    #[test]
    fn the_half_period_of_a_sinusoidal_walk_is_found_to_a_tenth_of_a_frame() {
        for period in [23.0, 27.4, 31.0, 55.5] {
            let half = walk(period, 2 * period as usize).half_period().expect("a cycle held");
            assert!((half - period / 2.0).abs() < 0.1, "period {period}: half {half}");
        }
    }

    #[test]
    fn less_than_a_cycle_gives_no_half_period() {
        assert_eq!(walk(40.0, 30).half_period(), None);
        assert_eq!(
            Rhythm::from_frames(Facing::Right, (0..80).map(|_| (Pose::standing(0.0, 0.0), 0.01)))
                .half_period(),
            None
        );
    }

    #[test]
    fn a_joint_mirrors_its_twin_half_a_cycle_before() {
        let (period, frames) = (30.0, 70);
        let rhythm = walk(period, frames);
        let half = rhythm.half_period().unwrap();
        let next = *walk(period, frames + 1).frames().last().unwrap().0;
        let mirrored = rhythm.mirrored(Joint::ShoulderL, half).unwrap();
        assert!(
            (mirrored - next.get(Joint::ShoulderL)).abs() < 0.5,
            "{mirrored} vs {}",
            next.get(Joint::ShoulderL)
        );
        assert_eq!(rhythm.mirrored(Joint::ShoulderL, frames as f64 + 1.0), None);
    }

    #[test]
    fn a_joint_repeats_itself_a_cycle_before() {
        let (period, frames) = (27.4, 70);
        let rhythm = walk(period, frames);
        let next = *walk(period, frames + 1).frames().last().unwrap().0;
        let repeated = rhythm.repeated(Joint::ShoulderR, Facing::Right).unwrap();
        let expected = next.get(Joint::ShoulderR);
        assert!((repeated - expected).abs() < 0.5, "{repeated} vs {expected}");
        assert_eq!(rhythm.repeated(Joint::ShoulderR, Facing::Left), None, "another facing");
        assert_eq!(walk(period, 25).repeated(Joint::ShoulderR, Facing::Right), None, "no cycle yet");
    }

    #[test]
    fn the_typical_score_is_the_median_of_the_last_cycle() {
        let pose = Pose::standing(0.0, 0.0);
        let mut rhythm = Rhythm::default();
        for i in 0..4 {
            rhythm.push(pose, 0.01 * f64::from(i), Facing::Left);
        }
        assert_eq!(rhythm.typical_score(), None);
        for i in 0..40 {
            rhythm.push(pose, if i % 5 == 0 { 0.5 } else { 0.02 }, Facing::Left);
        }
        assert_eq!(rhythm.typical_score(), Some(0.02));
        rhythm.push(pose, 0.02, Facing::Right);
        assert_eq!(rhythm.typical_score(), None, "a turn starts anew");
    }
}
