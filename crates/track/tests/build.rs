//! The build fitted to silhouettes: at the true poses, the width of the model that drew them.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose, Projection, floor};
use gaitrs_pef::{Observation, PefConfig};
use gaitrs_track::build::fit_width;

/// Ten poses of a stride, standing on the floor.
fn stride(model: &BodyModel, camera: &Camera) -> Vec<Pose> {
    (0..10)
        .map(|i| {
            let phase = std::f64::consts::TAU * i as f64 / 10.0;
            let mut pose = Pose::standing(150.0 + 8.0 * i as f64, 0.0);
            pose.set(Joint::HipR, 10.0 + 20.0 * phase.cos());
            pose.set(Joint::HipL, 10.0 - 20.0 * phase.cos());
            pose.set(Joint::KneeR, 30.0 + 25.0 * phase.sin());
            pose.set(Joint::KneeL, 30.0 - 25.0 * phase.sin());
            pose.set(Joint::ShoulderR, -15.0 * phase.cos());
            pose.set(Joint::ShoulderL, 15.0 * phase.cos());
            pose.set(Joint::ElbowR, 25.0);
            pose.set(Joint::ElbowL, 25.0);
            pose.y = floor::pose_y_on_floor(model, &pose, camera, 270.0);
            pose
        })
        .collect()
}

/// Walkers of widths 0.7 to 1.5 rendered cleanly: the width is found within 0.01, both
/// facings, and no frames give none.
#[test]
fn the_width_that_drew_the_silhouettes_is_found() {
    let camera = Camera::new(384, 288).unwrap();
    for (width, facing) in
        [(0.7, Facing::Right), (1.0, Facing::Left), (1.25, Facing::Right), (1.5, Facing::Left)]
    {
        let model = BodyModel::new(180.0, width).unwrap();
        let poses = stride(&model, &camera);
        let observations: Vec<Observation> = poses
            .iter()
            .map(|pose| {
                let projection = Projection::render(&model, pose, &camera, facing);
                Observation::new(&projection.mask(), &projection.edges(), 384, 288, 10.0).unwrap()
            })
            .collect();
        let frames: Vec<_> = observations.iter().zip(&poses).map(|(o, p)| (o, *p, facing)).collect();
        let fitted = fit_width(180.0, &camera, &frames, PefConfig::default()).unwrap().unwrap();
        assert!((fitted - width).abs() < 0.01, "width {width} fitted as {fitted}");
    }
    assert_eq!(fit_width(180.0, &camera, &[], PefConfig::default()).unwrap(), None);
}
