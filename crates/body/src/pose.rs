//! The state vector `P = (x, y, θ1 … θ10)` and the facing of the walker.

use crate::error::{BodyError, check_range};
use crate::joint::{JOINT_COUNT, Joint};

/// Which way the person faces, which is the walking direction in ordinary walking.
///
/// Facing image right (+1) the camera sees the subject's right side; facing image left (−1)
/// it sees the left side (method.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Facing {
    /// Facing +x, image right (`direction = +1`).
    Right,
    /// Facing −x, image left (`direction = -1`).
    Left,
}

impl Facing {
    /// Both facings, `Right` first.
    pub const BOTH: [Facing; 2] = [Facing::Right, Facing::Left];

    /// The facing for an API `direction` of +1 or −1.
    pub fn from_direction(direction: i64) -> Result<Facing, BodyError> {
        match direction {
            1 => Ok(Facing::Right),
            -1 => Ok(Facing::Left),
            other => Err(BodyError::InvalidDirection(other)),
        }
    }

    /// +1 when facing image right, −1 when facing image left.
    pub const fn sign(self) -> f64 {
        match self {
            Facing::Right => 1.0,
            Facing::Left => -1.0,
        }
    }

    /// The API's integer direction, +1 or −1.
    pub const fn direction(self) -> i64 {
        match self {
            Facing::Right => 1,
            Facing::Left => -1,
        }
    }
}

/// Largest magnitude accepted for the pelvis image position, in pixels.
pub const MAX_POSITION: f64 = 1.0e6;

/// A pose in the contract of method.md §7: the pelvis centre `(x, y)` in image pixels
/// (origin top-left, x right, y down) and the ten sagittal joint angles in degrees.
///
/// Angles are measured from the direction the person faces, so a pose does not depend on
/// which way the person walks across the image. For a segment from its proximal to its distal
/// point, `φ` is the angle of that vector from straight down, positive when the distal end is
/// forward; then `hip = φ(thigh)`, `knee = φ(thigh) − φ(shank)`,
/// `ankle = φ(foot) − φ(shank) − 90` (foot axis heel → toe), `shoulder = φ(upper arm)` and
/// `elbow = φ(forearm) − φ(upper arm)`.
///
/// ```
/// use gaitrs_body::{Joint, Pose};
/// let mut pose = Pose::standing(192.0, 150.0);
/// pose.set(Joint::KneeR, 60.0);
/// assert_eq!(pose.get(Joint::KneeR), 60.0);
/// assert!(pose.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Pelvis centre, image x in pixels.
    pub x: f64,
    /// Pelvis centre, image y in pixels.
    pub y: f64,
    /// Joint angles in degrees, indexed by [`Joint::index`].
    pub angles: [f64; JOINT_COUNT],
}

impl Pose {
    /// Upright standing at `(x, y)`: every angle zero (feet flat, arms hanging).
    pub const fn standing(x: f64, y: f64) -> Pose {
        Pose { x, y, angles: [0.0; JOINT_COUNT] }
    }

    /// The angle of `joint`, in degrees.
    pub fn get(&self, joint: Joint) -> f64 {
        self.angles[joint.index()]
    }

    /// Sets the angle of `joint`, in degrees.
    pub fn set(&mut self, joint: Joint, degrees: f64) {
        self.angles[joint.index()] = degrees;
    }

    /// Checks that every number is finite and every angle lies in [`Joint::range`].
    pub fn validate(&self) -> Result<(), BodyError> {
        check_range("x", self.x, -MAX_POSITION, MAX_POSITION)?;
        check_range("y", self.y, -MAX_POSITION, MAX_POSITION)?;
        for joint in Joint::ALL {
            let (min, max) = joint.range();
            check_range(joint.name(), self.get(joint), min, max)?;
        }
        Ok(())
    }
}
