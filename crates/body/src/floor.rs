//! Standing on the floor: where the pelvis must be for the body's lowest point to touch it.

use nalgebra::Point3;

use crate::camera::Camera;
use crate::kinematics::Skeleton;
use crate::model::BodyModel;
use crate::part::Part;
use crate::pose::{Facing, Pose};

/// How far the body's lowest point lies below the pelvis centre, in model units: the bottom
/// of the lowest sphere of any part. The walker's facing does not change it.
pub fn pelvis_height(model: &BodyModel, pose: &Pose) -> f64 {
    let skeleton = Skeleton::new(model, pose, Facing::Right, Point3::origin());
    Part::ALL
        .iter()
        .flat_map(|&part| {
            let geometry = model.geometry(part);
            [(geometry.start, geometry.start_radius), (geometry.end, geometry.end_radius)]
                .map(|(centre, radius)| skeleton.point(part, &centre).y + radius)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The image `y` of the pose's pelvis that puts the body's lowest point on a level floor.
///
/// The floor is given by `floor_row`, the image row where it crosses the walking plane. The
/// floor is a plane, so under perspective the near foot meets it lower in the image and the
/// far foot higher; this places the 3-D body on the 3-D floor.
pub fn pose_y_on_floor(model: &BodyModel, pose: &Pose, camera: &Camera, floor_row: f64) -> f64 {
    let (_, cy) = camera.principal_point();
    let pelvis = (floor_row - cy) - pelvis_height(model, pose);
    let shrink = 1.0 - (model.hip_half_spacing() / camera.focal()).powi(2);
    cy + pelvis / shrink
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Joint;
    use crate::proportions::HIP_HEIGHT;

    #[test]
    fn standing_the_pelvis_is_at_hip_height() {
        let model = BodyModel::new(200.0, 1.0).unwrap();
        let height = pelvis_height(&model, &Pose::standing(0.0, 0.0));
        assert!((height - HIP_HEIGHT * 200.0).abs() < 1e-9, "{height}");
    }

    #[test]
    fn a_pose_placed_on_the_floor_has_its_lowest_point_on_it() {
        let camera = Camera::new(384, 288).unwrap();
        let model = BodyModel::new(180.0, 1.0).unwrap();
        let mut pose = Pose::standing(150.0, 0.0);
        for (joint, angle) in
            [(Joint::KneeL, 30.0), (Joint::AnkleL, 30.0), (Joint::KneeR, 30.0), (Joint::AnkleR, 30.0)]
        {
            pose.set(joint, angle);
        }
        pose.y = pose_y_on_floor(&model, &pose, &camera, 260.0);
        // The pelvis sits at the walking plane, so its world height above the floor equals
        // the pelvis height.
        let pelvis = camera.pelvis_position(pose.x, pose.y, model.hip_half_spacing());
        let (_, cy) = camera.principal_point();
        assert!(((260.0 - cy) - pelvis.y - pelvis_height(&model, &pose)).abs() < 1e-9);
        // Crouching on flat feet brings the pelvis down by the shank's lost height.
        let crouch = HIP_HEIGHT * 180.0 - pelvis_height(&model, &pose);
        let expected = crate::proportions::SHANK_LENGTH * 180.0 * (1.0 - 30f64.to_radians().cos());
        assert!((crouch - expected).abs() < 1e-9, "{crouch} vs {expected}");
    }
}
