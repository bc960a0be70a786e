//! Image points of the joints, heels and toes, and the joint angles measured back from them.

use nalgebra::{Point2, Vector2};

use crate::camera::Camera;
use crate::joint::{JOINT_COUNT, Joint};
use crate::kinematics::Skeleton;
use crate::model::BodyModel;
use crate::part::Part;
use crate::pose::{Facing, Pose};

/// The image points of one side's joints.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SideLandmarks {
    /// Hip joint centre.
    pub hip: Point2<f64>,
    /// Knee joint centre.
    pub knee: Point2<f64>,
    /// Ankle joint centre.
    pub ankle: Point2<f64>,
    /// Heel end of the foot axis.
    pub heel: Point2<f64>,
    /// Toe end of the foot axis.
    pub toe: Point2<f64>,
    /// Shoulder joint centre.
    pub shoulder: Point2<f64>,
    /// Elbow joint centre.
    pub elbow: Point2<f64>,
    /// Wrist joint centre.
    pub wrist: Point2<f64>,
}

/// The image points of both sides' joints (the subject's own left and right).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Landmarks {
    /// The subject's left side.
    pub left: SideLandmarks,
    /// The subject's right side.
    pub right: SideLandmarks,
}

impl Landmarks {
    /// The landmarks of `model` at `pose`, facing `facing`, seen by `camera`.
    pub fn of_pose(model: &BodyModel, pose: &Pose, camera: &Camera, facing: Facing) -> Landmarks {
        let pelvis = camera.pelvis_position(pose.x, pose.y, model.hip_half_spacing());
        Landmarks::project(model, &Skeleton::new(model, pose, facing, pelvis), camera)
    }

    /// Projects the landmarks of a posed skeleton.
    pub fn project(model: &BodyModel, skeleton: &Skeleton, camera: &Camera) -> Landmarks {
        let mut landmarks = Landmarks::default();
        landmarks.update(model, skeleton, camera, &Part::ALL);
        landmarks
    }

    /// Projects anew the landmarks on `parts` (a part holds its proximal joint and, for a foot,
    /// the heel and toe, for a forearm the wrist), the others kept.
    pub fn update(&mut self, model: &BodyModel, skeleton: &Skeleton, camera: &Camera, parts: &[Part]) {
        for &part in parts {
            let image = |local| camera.project(&skeleton.point(part, local));
            let joint = || camera.project(&skeleton.joint(part));
            let side = match part {
                Part::ThighL | Part::ShankL | Part::FootL | Part::UpperArmL | Part::ForearmL => {
                    &mut self.left
                }
                Part::ThighR | Part::ShankR | Part::FootR | Part::UpperArmR | Part::ForearmR => {
                    &mut self.right
                }
                _ => continue,
            };
            match part {
                Part::ThighL | Part::ThighR => side.hip = joint(),
                Part::ShankL | Part::ShankR => side.knee = joint(),
                Part::FootL | Part::FootR => {
                    let foot = model.geometry(part);
                    (side.ankle, side.heel, side.toe) = (joint(), image(&foot.start), image(&foot.end));
                }
                Part::UpperArmL | Part::UpperArmR => side.shoulder = joint(),
                _ => (side.elbow, side.wrist) = (joint(), image(&model.geometry(part).distal)),
            }
        }
    }

    /// The image midpoint of the two hip joint centres: the contract's `(x, y)`.
    pub fn pelvis(&self) -> Point2<f64> {
        Point2::from((self.left.hip.coords + self.right.hip.coords) / 2.0)
    }

    /// The ten joint angles measured from the landmarks by the contract's definitions
    /// (method.md §7), for a walker facing `facing`, in [`Joint::ALL`] order.
    pub fn measured_angles(&self, facing: Facing) -> [f64; JOINT_COUNT] {
        let phi = |from: Point2<f64>, to: Point2<f64>| segment_phi(to - from, facing);
        let side = |s: &SideLandmarks| {
            let (thigh, shank) = (phi(s.hip, s.knee), phi(s.knee, s.ankle));
            let (upper_arm, forearm) = (phi(s.shoulder, s.elbow), phi(s.elbow, s.wrist));
            [thigh, thigh - shank, phi(s.heel, s.toe) - shank - 90.0, upper_arm, forearm - upper_arm]
        };
        let ([hl, kl, al, sl, el], [hr, kr, ar, sr, er]) = (side(&self.left), side(&self.right));
        let mut angles = [hl, kl, al, hr, kr, ar, sl, el, sr, er];
        for (angle, joint) in angles.iter_mut().zip(Joint::ALL) {
            let min = joint.range().0;
            *angle = min + (*angle - min).rem_euclid(360.0);
        }
        angles
    }
}

/// `φ` of an image vector: degrees from straight down, positive toward `facing`.
pub fn segment_phi(v: Vector2<f64>, facing: Facing) -> f64 {
    (facing.sign() * v.x).atan2(v.y).to_degrees()
}
