//! What a tracked frame may change: each joint within its window about the last frame
//! (`TrackConfig::change_window`), and the ankles by the polish alone.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose};
use gaitrs_track::{Status, TrackConfig, Tracker, frame_change};

mod common;

use common::{H, W, key_poses, observe, walk};

/// The pose started from (the truth of a clean frame, refined) and the next frame's, tracked
/// on a clean frame of `next`'s `joint` turned by `turn` degrees, without recovery.
fn track_turned(joint: Joint, turn: f64, change_window: f64) -> (Pose, Pose) {
    let (model, camera) = (BodyModel::new(180.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let truth = walk(&model, &camera, Facing::Right, 2);
    let mut turned = truth[1];
    turned.set(joint, truth[1].get(joint) + turn);
    let config = TrackConfig { change_window, failure_score: 1.0, ..TrackConfig::default() };
    let mut tracker = Tracker::new(model.clone(), &camera, config, key_poses()).unwrap();
    let first = tracker.start(truth[0], Facing::Right, &observe(&model, &truth[0], &camera, Facing::Right));
    let next = tracker.step(&observe(&model, &turned, &camera, Facing::Right));
    assert_eq!(next.status, Status::Tracked);
    (first.pose.unwrap(), next.pose.unwrap())
}

/// The next frame shows the near knee bent 60° more than the walk's, a change no walker makes
/// in a frame: no joint of the tracked frame leaves its window about the last.
#[test]
fn a_tracked_frame_keeps_each_joint_within_its_window() {
    let (first, next) = track_turned(Joint::KneeR, 60.0, 1.0);
    for joint in Joint::ALL {
        let change = (next.get(joint) - first.get(joint)).abs();
        assert!(change <= frame_change(joint) + 1e-9, "{} moved {change:.2}°", joint.name());
    }
}

/// The ankles are polished only, not turned by Algorithm 1: with the near foot turned 25° in
/// the next frame, the ankle follows by at most the polish's reach, 2° + 1° + 0.5° in each of
/// the two passes.
#[test]
fn an_ankle_moves_by_the_polish_alone() {
    let (first, next) = track_turned(Joint::AnkleR, 25.0, 1.0);
    let change = (next.get(Joint::AnkleR) - first.get(Joint::AnkleR)).abs();
    eprintln!("ankle moved {change:.2}°");
    assert!(change <= 2.0 * 3.5 + 1e-9, "{change:.2}°");
}
