//! Angles in → projected joint positions → angles measured back: the kinematic tree, the
//! camera and the contract's angle definitions agree with one another.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Landmarks, Pose};
use proptest::prelude::*;

/// A random pose within every joint's range, anywhere in or near the image.
fn any_pose() -> impl Strategy<Value = Pose> {
    let angles: Vec<_> = Joint::ALL
        .iter()
        .map(|joint| {
            let (min, max) = joint.range();
            min..max
        })
        .collect();
    (-100.0..500.0f64, -100.0..400.0f64, angles).prop_map(|(x, y, angles)| Pose {
        x,
        y,
        angles: angles.try_into().unwrap(),
    })
}

fn any_facing() -> impl Strategy<Value = Facing> {
    prop_oneof![Just(Facing::Right), Just(Facing::Left)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn angles_measured_from_projected_joints_equal_the_pose(
        pose in any_pose(),
        facing in any_facing(),
        stature in 60.0..400.0f64,
        width in 0.6..1.6f64,
        focal in 200.0..5000.0f64,
    ) {
        let camera = Camera::with_intrinsics(384, 288, focal, 191.5, 143.5).unwrap();
        let model = BodyModel::new(stature, width).unwrap();
        let measured = Landmarks::of_pose(&model, &pose, &camera, facing).measured_angles(facing);
        for joint in Joint::ALL {
            let error = measured[joint.index()] - pose.get(joint);
            prop_assert!(error.abs() < 1e-6, "{} in {} measured {}", joint.name(), pose.get(joint), measured[joint.index()]);
        }
    }

    #[test]
    fn the_pose_position_is_the_image_midpoint_of_the_hips(
        pose in any_pose(), facing in any_facing(), stature in 60.0..400.0f64,
    ) {
        let camera = Camera::new(352, 240).unwrap();
        let model = BodyModel::new(stature, 1.0).unwrap();
        let pelvis = Landmarks::of_pose(&model, &pose, &camera, facing).pelvis();
        prop_assert!((pelvis.x - pose.x).abs() < 1e-9 && (pelvis.y - pose.y).abs() < 1e-9);
    }
}

#[test]
fn forward_is_the_facing_direction() {
    let camera = Camera::new(384, 288).unwrap();
    let model = BodyModel::new(200.0, 1.0).unwrap();
    let mut pose = Pose::standing(192.0, 140.0);
    pose.set(Joint::HipR, 30.0);
    pose.set(Joint::ShoulderL, 20.0);
    for facing in Facing::BOTH {
        let points = Landmarks::of_pose(&model, &pose, &camera, facing);
        // A flexed hip puts the knee forward; a flexed shoulder puts the elbow forward.
        assert!(facing.sign() * (points.right.knee.x - points.right.hip.x) > 20.0);
        assert!(facing.sign() * (points.left.elbow.x - points.left.shoulder.x) > 10.0);
        // A flat foot points forward: the toe is ahead of the heel.
        assert!(facing.sign() * (points.left.toe.x - points.left.heel.x) > 20.0);
        // Knees below hips, the head above.
        assert!(points.right.knee.y > points.right.hip.y);
    }
}
