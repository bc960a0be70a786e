//! A walker for the track crate's tests and benchmarks: the model rendered cleanly (its
//! silhouette and ideal edges) along a smooth normal-looking gait.

use gaitrs_body::{BodyModel, Camera, Facing, Pose, Projection, floor};
use gaitrs_pef::{Observation, PefConfig};

pub const W: usize = 384;
pub const H: usize = 288;

/// A smooth normal-looking gait: right heel strike at phase 0, the left side half a cycle on.
pub fn gait(phase: f64) -> [f64; 10] {
    let side = |p: f64| {
        let c = |shift: f64| (std::f64::consts::TAU * (p - shift)).cos();
        let hip = 10.0 + 20.0 * c(0.0);
        let knee = 32.0 - 27.0 * c(0.72);
        let ankle = 2.0 + 8.0 * c(0.45);
        let shoulder = -2.0 - 14.0 * c(0.0);
        let elbow = 30.0 - 10.0 * c(0.0);
        [hip, knee, ankle, shoulder, elbow]
    };
    let ([hr, kr, ar, sr, er], [hl, kl, al, sl, el]) = (side(phase), side(phase + 0.5));
    [hl, kl, al, hr, kr, ar, sl, el, sr, er]
}

/// The true poses of a walker crossing the image facing `facing`.
pub fn walk(model: &BodyModel, camera: &Camera, facing: Facing, frames: usize) -> Vec<Pose> {
    (0..frames)
        .map(|i| {
            let t = i as f64 / 25.0;
            let x = if facing == Facing::Right { 80.0 + 130.0 * t } else { 300.0 - 130.0 * t };
            let mut pose = Pose { x, y: 0.0, angles: gait(0.9 * t) };
            pose.y = floor::pose_y_on_floor(model, &pose, camera, 270.0);
            pose
        })
        .collect()
}

/// A clean frame: the silhouette and the ideal edge map.
pub fn observe(model: &BodyModel, pose: &Pose, camera: &Camera, facing: Facing) -> Observation {
    let projection = Projection::render(model, pose, camera, facing);
    Observation::new(&projection.mask(), &projection.edges(), W, H, PefConfig::default().mu).unwrap()
}

/// The mean gait of this walker at six phases: stand-ins for the shipped key poses.
pub fn key_poses() -> Vec<[f64; 10]> {
    (0..6).map(|k| gait(k as f64 / 6.0 + 1.0 / 12.0)).collect()
}
