//! The ten sagittal joint angles of the state vector, in the contract's order.

/// One of the ten one-DOF joints whose angles make up the pose (method.md §7).
///
/// The order of [`Joint::ALL`] is the order of the angle columns in `pose.csv`.
/// `L`/`R` are the subject's own left and right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Left hip: φ(left thigh).
    HipL,
    /// Left knee: φ(thigh) − φ(shank), flexion positive.
    KneeL,
    /// Left ankle: φ(foot) − φ(shank) − 90°, dorsiflexion positive.
    AnkleL,
    /// Right hip.
    HipR,
    /// Right knee.
    KneeR,
    /// Right ankle.
    AnkleR,
    /// Left shoulder: φ(left upper arm).
    ShoulderL,
    /// Left elbow: φ(forearm) − φ(upper arm), flexion positive.
    ElbowL,
    /// Right shoulder.
    ShoulderR,
    /// Right elbow.
    ElbowR,
}

/// Number of joint angles in a pose.
pub const JOINT_COUNT: usize = 10;

impl Joint {
    /// All joints, in the contract's column order.
    pub const ALL: [Joint; JOINT_COUNT] = [
        Joint::HipL,
        Joint::KneeL,
        Joint::AnkleL,
        Joint::HipR,
        Joint::KneeR,
        Joint::AnkleR,
        Joint::ShoulderL,
        Joint::ElbowL,
        Joint::ShoulderR,
        Joint::ElbowR,
    ];

    /// The same joint of the other side (`hip_l` ↔ `hip_r`).
    pub const fn opposite(self) -> Joint {
        use Joint::*;
        match self {
            HipL => HipR,
            KneeL => KneeR,
            AnkleL => AnkleR,
            HipR => HipL,
            KneeR => KneeL,
            AnkleR => AnkleL,
            ShoulderL => ShoulderR,
            ElbowL => ElbowR,
            ShoulderR => ShoulderL,
            ElbowR => ElbowL,
        }
    }

    /// The contract's name of the joint (`hip_l`, `knee_l`, …).
    pub const fn name(self) -> &'static str {
        match self {
            Joint::HipL => "hip_l",
            Joint::KneeL => "knee_l",
            Joint::AnkleL => "ankle_l",
            Joint::HipR => "hip_r",
            Joint::KneeR => "knee_r",
            Joint::AnkleR => "ankle_r",
            Joint::ShoulderL => "shoulder_l",
            Joint::ElbowL => "elbow_l",
            Joint::ShoulderR => "shoulder_r",
            Joint::ElbowR => "elbow_r",
        }
    }

    /// Position of the joint in [`Joint::ALL`] and in a pose's angle array.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The range of angles, in degrees, that a pose may hold for this joint.
    ///
    /// Wider than the range of motion of any walker (so that a tracker is never clipped
    /// by it), narrow enough to reject numbers that cannot be a human joint.
    pub const fn range(self) -> (f64, f64) {
        match self {
            Joint::HipL | Joint::HipR => (-90.0, 150.0),
            Joint::KneeL | Joint::KneeR => (-30.0, 170.0),
            Joint::AnkleL | Joint::AnkleR => (-90.0, 90.0),
            Joint::ShoulderL | Joint::ShoulderR => (-120.0, 200.0),
            Joint::ElbowL | Joint::ElbowR => (-30.0, 170.0),
        }
    }

    /// The joint's range of motion, degrees: what a person's joint can do (normative active
    /// ranges, e.g. AAOS, rounded outward): hip −40…+125, knee −10…+150, ankle −50…+35,
    /// shoulder −60…+180, elbow −5…+150. A tracker keeps its estimates within it; a pose may
    /// hold more ([`Joint::range`]).
    pub const fn motion_range(self) -> (f64, f64) {
        match self {
            Joint::HipL | Joint::HipR => (-40.0, 125.0),
            Joint::KneeL | Joint::KneeR => (-10.0, 150.0),
            Joint::AnkleL | Joint::AnkleR => (-50.0, 35.0),
            Joint::ShoulderL | Joint::ShoulderR => (-60.0, 180.0),
            Joint::ElbowL | Joint::ElbowR => (-5.0, 150.0),
        }
    }

    /// The part the joint turns: the segment below it (the foot for the ankle).
    pub const fn part(self) -> crate::Part {
        use crate::Part;
        match self {
            Joint::HipL => Part::ThighL,
            Joint::KneeL => Part::ShankL,
            Joint::AnkleL => Part::FootL,
            Joint::HipR => Part::ThighR,
            Joint::KneeR => Part::ShankR,
            Joint::AnkleR => Part::FootR,
            Joint::ShoulderL => Part::UpperArmL,
            Joint::ElbowL => Part::ForearmL,
            Joint::ShoulderR => Part::UpperArmR,
            Joint::ElbowR => Part::ForearmR,
        }
    }

    /// How the part's segment angle φ changes with the joint angle: +1, but −1 for the knee,
    /// whose flexion turns the shank backward (method.md §7).
    pub const fn segment_sign(self) -> f64 {
        match self {
            Joint::KneeL | Joint::KneeR => -1.0,
            _ => 1.0,
        }
    }

    /// Looks a joint up by its contract name.
    pub fn from_name(name: &str) -> Option<Joint> {
        Joint::ALL.into_iter().find(|joint| joint.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_csv_column_order() {
        let names: Vec<_> = Joint::ALL.iter().map(|j| j.name()).collect();
        assert_eq!(
            names.join(","),
            "hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r,shoulder_l,elbow_l,shoulder_r,elbow_r"
        );
        for (i, joint) in Joint::ALL.iter().enumerate() {
            assert_eq!(joint.index(), i);
            assert_eq!(Joint::from_name(joint.name()), Some(*joint));
        }
        assert_eq!(Joint::from_name("hip"), None);
    }

    #[test]
    fn the_range_of_motion_lies_within_the_range_a_pose_may_hold() {
        for joint in Joint::ALL {
            let ((lo, hi), (min, max)) = (joint.motion_range(), joint.range());
            assert!(min <= lo && lo < 0.0 && 0.0 < hi && hi <= max, "{}", joint.name());
        }
    }

    #[test]
    fn each_joint_turns_its_own_part_by_the_contract() {
        use crate::kinematics::segment_angle;
        for joint in Joint::ALL {
            let mut pose = crate::Pose::standing(0.0, 0.0);
            let before = segment_angle(joint.part(), &pose);
            pose.set(joint, 5.0);
            assert_eq!(
                segment_angle(joint.part(), &pose) - before,
                5.0 * joint.segment_sign(),
                "{}",
                joint.name()
            );
        }
    }
}
