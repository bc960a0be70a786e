//! Generic human proportions, as fractions of stature.
//!
//! Segment lengths are the anthropometric fractions of Drillis & Contini (1966), as tabulated
//! by D. A. Winter, *Biomechanics and Motor Control of Human Movement*, Fig. 4.1: hip joint at
//! 0.530 of stature, thigh 0.245, shank 0.246, ankle height 0.039, foot length 0.152, shoulder
//! at 0.818, upper arm 0.186, forearm 0.146, hand 0.108, chin at 0.870. The radii are ours:
//! half the sagittal (front–back) depth of each segment for a typical adult, which is the
//! width a side-view camera sees. The lateral offsets are half the distance between the two
//! hip joint centres and between the two shoulder joint centres.

/// Height of the hip joint centre above the floor when standing.
pub const HIP_HEIGHT: f64 = 0.530;
/// Hip joint centre to waist (the lower torso's axis).
pub const LOWER_TORSO_LENGTH: f64 = 0.100;
/// Waist to shoulder joint centre (the upper torso's joint chain).
pub const UPPER_TORSO_LENGTH: f64 = 0.188;
/// Length of the upper torso's cone, shorter than its joint chain so that its rounded top
/// ends at the base of the neck instead of rising above the shoulders.
pub const UPPER_TORSO_CONE_LENGTH: f64 = 0.165;
/// Shoulder joint centre to chin level (the neck).
pub const NECK_LENGTH: f64 = 0.052;
/// Radius of the head sphere; it sits on the neck, so its top is at stature 1.0.
pub const HEAD_RADIUS: f64 = 0.065;
/// Hip to knee.
pub const THIGH_LENGTH: f64 = 0.245;
/// Knee to ankle.
pub const SHANK_LENGTH: f64 = 0.246;
/// Height of the ankle joint centre above the sole.
pub const ANKLE_HEIGHT: f64 = 0.039;
/// Back of the heel to the tip of the toes.
pub const FOOT_LENGTH: f64 = 0.152;
/// How far the back of the heel lies behind the ankle joint centre.
pub const HEEL_BEHIND_ANKLE: f64 = 0.035;
/// Shoulder to elbow.
pub const UPPER_ARM_LENGTH: f64 = 0.186;
/// Elbow to wrist.
pub const FOREARM_LENGTH: f64 = 0.146;
/// How far past the wrist the forearm's cone reaches, to cover a relaxed hand (hand length
/// 0.108: the cone's rounded end then reaches about the knuckles).
pub const HAND_REACH: f64 = 0.045;
/// Half the distance between the hip joint centres, along the depth axis.
pub const HIP_HALF_SPACING: f64 = 0.053;
/// Half the distance between the shoulder joint centres, along the depth axis.
pub const SHOULDER_HALF_SPACING: f64 = 0.100;

/// Radii, as fractions of stature, at the proximal and distal ends of each cone.
pub mod radius {
    /// Lower torso at the hips and at the waist.
    pub const LOWER_TORSO: (f64, f64) = (0.065, 0.060);
    /// Upper torso at the waist and at the chest.
    pub const UPPER_TORSO: (f64, f64) = (0.060, 0.062);
    /// Neck at its base and under the chin.
    pub const NECK: (f64, f64) = (0.028, 0.025);
    /// Thigh at the hip and at the knee.
    pub const THIGH: (f64, f64) = (0.050, 0.032);
    /// Shank at the knee and at the ankle.
    pub const SHANK: (f64, f64) = (0.032, 0.020);
    /// Foot at the heel and at the toes.
    pub const FOOT: (f64, f64) = (0.020, 0.011);
    /// Upper arm at the shoulder and at the elbow.
    pub const UPPER_ARM: (f64, f64) = (0.030, 0.022);
    /// Forearm at the elbow and at the hand.
    pub const FOREARM: (f64, f64) = (0.022, 0.019);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_add_up_to_stature() {
        assert!((THIGH_LENGTH + SHANK_LENGTH + ANKLE_HEIGHT - HIP_HEIGHT).abs() < 1e-12);
        let head_top = HIP_HEIGHT + LOWER_TORSO_LENGTH + UPPER_TORSO_LENGTH + NECK_LENGTH + 2.0 * HEAD_RADIUS;
        assert!((head_top - 1.0).abs() < 1e-12, "head top at {head_top}");
        // The sole of a flat foot touches the floor.
        assert!(ANKLE_HEIGHT - radius::FOOT.0 > 0.0);
    }
}
