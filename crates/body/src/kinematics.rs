//! Forward kinematics: the pose's joint angles through the kinematic tree, Eq. (1).
//!
//! A child's frame is reached from its parent's by `X' = T(t) Rz(θz) X`: the translation to
//! the joint, then the rotation about the axis perpendicular to the image plane, the one free
//! rotation of the 12-DOF model (the paper's `Rx Ry Rz T` with `t` expressed after rotation is
//! the same map). The root adds `Ry(π)` for a walker facing image left: turning round about
//! the vertical axis, which also brings the left side nearer the camera.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::joint::Joint;
use crate::model::BodyModel;
use crate::part::{PART_COUNT, Part};
use crate::pose::{Facing, Pose};

/// The absolute sagittal angle `φ` of each part, degrees from straight down, positive
/// forward (method.md §7). Torso, neck and head point straight up (180°).
pub fn segment_angle(part: Part, pose: &Pose) -> f64 {
    let a = |joint: Joint| pose.get(joint);
    match part {
        Part::LowerTorso | Part::UpperTorso | Part::Neck | Part::Head => 180.0,
        Part::ThighL => a(Joint::HipL),
        Part::ThighR => a(Joint::HipR),
        Part::ShankL => a(Joint::HipL) - a(Joint::KneeL),
        Part::ShankR => a(Joint::HipR) - a(Joint::KneeR),
        Part::FootL => a(Joint::HipL) - a(Joint::KneeL) + 90.0 + a(Joint::AnkleL),
        Part::FootR => a(Joint::HipR) - a(Joint::KneeR) + 90.0 + a(Joint::AnkleR),
        Part::UpperArmL => a(Joint::ShoulderL),
        Part::UpperArmR => a(Joint::ShoulderR),
        Part::ForearmL => a(Joint::ShoulderL) + a(Joint::ElbowL),
        Part::ForearmR => a(Joint::ShoulderR) + a(Joint::ElbowR),
    }
}

/// The joint rotation of `part` relative to its parent, `φ(part) − φ(parent)`, in degrees.
pub fn relative_angle(part: Part, pose: &Pose) -> f64 {
    let parent = part.parent().map_or(0.0, |parent| segment_angle(parent, pose));
    segment_angle(part, pose) - parent
}

/// The frames of all 14 parts for one pose, in camera coordinates.
#[derive(Debug, Clone)]
pub struct Skeleton {
    root: Isometry3<f64>,
    facing: Facing,
    frames: [Isometry3<f64>; PART_COUNT],
}

impl Skeleton {
    /// Poses `model` at `pose`, facing `facing`, in front of a camera whose walking plane is
    /// at depth `pelvis.z`.
    pub fn new(model: &BodyModel, pose: &Pose, facing: Facing, pelvis: Point3<f64>) -> Skeleton {
        let turn = match facing {
            Facing::Right => UnitQuaternion::identity(),
            Facing::Left => UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI),
        };
        let root = Isometry3::from_parts(Translation3::from(pelvis.coords), turn);
        let mut skeleton = Skeleton { root, facing, frames: [root; PART_COUNT] };
        skeleton.repose(model, pose, &Part::ALL);
        skeleton
    }

    /// Poses `parts` anew at `pose`, each after its parent (as [`Part::ALL`] and
    /// [`Part::subtree`] list them), the other parts' frames kept: after a change of the
    /// angles that turn `parts` alone, the same frames as [`Skeleton::new`]'s.
    pub fn repose(&mut self, model: &BodyModel, pose: &Pose, parts: &[Part]) {
        for &part in parts {
            let geometry = model.geometry(part);
            // Rz(−φ) turns local +y (down) to (sin φ, cos φ): the distal end forward for φ > 0.
            let rotation =
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -relative_angle(part, pose).to_radians());
            let local = Isometry3::from_parts(Translation3::from(geometry.joint_offset), rotation);
            let parent = part.parent().map_or(self.root, |parent| self.frames[parent.index()]);
            self.frames[part.index()] = parent * local;
        }
    }

    /// Whether this skeleton stands with its pelvis at `pelvis`, facing `facing`.
    pub fn is_at(&self, pelvis: Point3<f64>, facing: Facing) -> bool {
        self.facing == facing && self.root.translation.vector == pelvis.coords
    }

    /// The frame of `part`: maps its local coordinates to camera coordinates.
    pub fn frame(&self, part: Part) -> &Isometry3<f64> {
        &self.frames[part.index()]
    }

    /// A point given in `part`'s local coordinates, in camera coordinates.
    pub fn point(&self, part: Part, local: &Vector3<f64>) -> Point3<f64> {
        self.frames[part.index()] * Point3::from(*local)
    }

    /// The part's proximal joint centre, in camera coordinates.
    pub fn joint(&self, part: Part) -> Point3<f64> {
        self.point(part, &Vector3::zeros())
    }
}
