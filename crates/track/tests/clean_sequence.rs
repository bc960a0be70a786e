//! The tracker on clean renderings of the model walking: started from the true first pose,
//! it follows the pose frame by frame.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Projection};
use gaitrs_track::{Status, TrackConfig, Tracker};

mod common;

use common::{H, W, key_poses, observe, walk};

/// Mean absolute errors: pelvis (px), and per joint (degrees).
fn track(facing: Facing, config: TrackConfig) -> (f64, [f64; 10], usize) {
    let (model, camera) = (BodyModel::new(180.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let truth = walk(&model, &camera, facing, 36);
    let mut tracker = Tracker::new(model.clone(), &camera, config, key_poses()).unwrap();
    let (mut pelvis, mut joints, mut tracked) = (0.0, [0.0; 10], 0);
    for (i, true_pose) in truth.iter().enumerate() {
        let observation = observe(&model, true_pose, &camera, facing);
        let step =
            if i == 0 { tracker.start(*true_pose, facing, &observation) } else { tracker.step(&observation) };
        let pose = step.pose.expect("a person in every frame");
        let expected: &[Status] =
            if i == 0 { &[Status::Started] } else { &[Status::Tracked, Status::Recovered] };
        tracked += usize::from(expected.contains(&step.status));
        pelvis += ((pose.x - true_pose.x).powi(2) + (pose.y - true_pose.y).powi(2)).sqrt();
        for joint in Joint::ALL {
            joints[joint.index()] += (pose.get(joint) - true_pose.get(joint)).abs();
        }
    }
    let n = truth.len() as f64;
    (pelvis / n, joints.map(|e| e / n), tracked)
}

/// Started from the truth, the tracker follows a walking cycle: every joint within 5° on
/// average (near and far, legs and arms; measured 0.7–4.4°) and the pelvis within 1.2 px.
#[test]
fn a_walker_is_followed_over_a_cycle() {
    let (pelvis, joints, tracked) = track(Facing::Right, TrackConfig::default());
    for joint in Joint::ALL {
        eprintln!("{:12} {:.2}°", joint.name(), joints[joint.index()]);
    }
    eprintln!("pelvis {pelvis:.2} px, tracked {tracked}");
    assert_eq!(tracked, 36);
    assert!(pelvis < 1.2, "pelvis error {pelvis:.2} px");
    for joint in Joint::ALL {
        assert!(joints[joint.index()] < 5.0, "{} error {:.2}°", joint.name(), joints[joint.index()]);
    }
}

/// The particle filter behind the same tracker (CONDENSATION, 300 particles) follows the same
/// cycle, more loosely: the pelvis within 2 px and every joint within 8° on average (measured
/// 1.1 px, 1.5–5.3°, the knees worst), and the same seed gives the same run, bit for bit.
#[test]
fn a_particle_filter_follows_the_cycle_too() {
    let config = TrackConfig { particles: 300, ..TrackConfig::default() };
    let (pelvis, joints, tracked) = track(Facing::Right, config);
    for joint in Joint::ALL {
        eprintln!("{:12} {:.2}°", joint.name(), joints[joint.index()]);
    }
    eprintln!("pelvis {pelvis:.2} px, tracked {tracked}");
    assert_eq!(tracked, 36);
    assert!(pelvis < 2.0, "pelvis error {pelvis:.2} px");
    for joint in Joint::ALL {
        assert!(joints[joint.index()] < 8.0, "{} error {:.2}°", joint.name(), joints[joint.index()]);
    }
    assert_eq!(track(Facing::Right, config), (pelvis, joints, tracked));
}

/// Algorithm 1 alone: each near-leg joint of a clean frame, turned 6° off the truth either way,
/// comes back to within a degree.
#[test]
fn algorithm_1_brings_a_near_leg_joint_back() {
    use gaitrs_pef::Evaluator;
    use gaitrs_track::refine::refine_joint;
    let facing = Facing::Right;
    let (model, camera) = (BodyModel::new(180.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let truth = walk(&model, &camera, facing, 6)[5];
    let observation = observe(&model, &truth, &camera, facing);
    let config = TrackConfig::default();
    for joint in [Joint::HipR, Joint::KneeR, Joint::AnkleR] {
        for delta in [-6.0, 6.0] {
            let mut pose = truth;
            pose.set(joint, truth.get(joint) + delta);
            let mut projection = Projection::render(&model, &pose, &camera, facing);
            let mut evaluator = Evaluator::new(config.pef).unwrap();
            refine_joint(
                joint,
                joint.motion_range(),
                &model,
                &mut pose,
                &config,
                &observation,
                &mut projection,
                &mut evaluator,
            );
            let error = pose.get(joint) - truth.get(joint);
            assert!(error.abs() < 1.0, "{} started {delta:+}° off ends {error:+.2}° off", joint.name());
        }
    }
}

/// From the key poses alone the tracker finds the walker's facing and a pose near the truth.
#[test]
fn initialization_finds_the_facing_and_the_pose() {
    let (model, camera) = (BodyModel::new(180.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    for facing in Facing::BOTH {
        for frame in [3, 10, 17] {
            let truth = walk(&model, &camera, facing, 20)[frame];
            let observation = observe(&model, &truth, &camera, facing);
            let mut tracker =
                Tracker::new(model.clone(), &camera, TrackConfig::default(), key_poses()).unwrap();
            let step = tracker.step(&observation);
            let pose = step.pose.unwrap();
            assert_eq!(step.status, Status::Initialized);
            assert_eq!(tracker.facing(), facing, "frame {frame}");
            assert!(
                (pose.x - truth.x).abs() < 3.0 && (pose.y - truth.y).abs() < 3.0,
                "frame {frame}: {pose:?}"
            );
            let near = if facing == Facing::Right { Joint::HipR } else { Joint::HipL };
            assert!(
                (pose.get(near) - truth.get(near)).abs() < 6.0,
                "frame {frame}: near hip {}",
                pose.get(near)
            );
        }
    }
}

/// Started from a wrong pose (the legs exchanged, the arms 25° off, 6 px away), the tracker finds
/// the walker again at once: its S passes the failure threshold, the key poses fit better, and
/// from the next frame on the near hip stays within 5°, the pelvis within 2 px, and the near
/// leg's joints average under 6° (measured: a single frame's knee swings off and back).
#[test]
fn a_wrong_initial_pose_is_recovered() {
    let facing = Facing::Right;
    let (model, camera) = (BodyModel::new(180.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let truth = walk(&model, &camera, facing, 16);
    let mut wrong = truth[0];
    for (l, r) in [(Joint::HipL, Joint::HipR), (Joint::KneeL, Joint::KneeR), (Joint::AnkleL, Joint::AnkleR)] {
        wrong.set(l, truth[0].get(r));
        wrong.set(r, truth[0].get(l));
    }
    for arm in [Joint::ShoulderL, Joint::ShoulderR] {
        wrong.set(arm, truth[0].get(arm) + 25.0);
    }
    wrong.x += 6.0;
    let mut tracker = Tracker::new(model.clone(), &camera, TrackConfig::default(), key_poses()).unwrap();
    let near_leg = [Joint::HipR, Joint::KneeR, Joint::AnkleR];
    let mut errors = [0.0; 3];
    for (i, true_pose) in truth.iter().enumerate() {
        let observation = observe(&model, true_pose, &camera, facing);
        let step =
            if i == 0 { tracker.start(wrong, facing, &observation) } else { tracker.step(&observation) };
        let pose = step.pose.unwrap();
        if i == 1 {
            assert_eq!(step.status, Status::Recovered);
        }
        if i >= 1 {
            let hip = (pose.get(Joint::HipR) - true_pose.get(Joint::HipR)).abs();
            assert!(hip < 5.0, "frame {i}: near hip off by {hip:.1}°");
            assert!((pose.x - true_pose.x).hypot(pose.y - true_pose.y) < 2.0, "frame {i}: pelvis");
            for (error, joint) in errors.iter_mut().zip(near_leg) {
                *error += (pose.get(joint) - true_pose.get(joint)).abs() / (truth.len() - 1) as f64;
            }
        }
    }
    for (error, joint) in errors.iter().zip(near_leg) {
        assert!(*error < 6.0, "{} off by {error:.1}° on average", joint.name());
    }
}
