//! Fuzzing the tracker, with proptest: short sequences of random frames of any size (a rendered
//! walker moved about, random bytes, all off, all on, blocks) through trackers of any body model, any
//! key poses and any configuration within its bounds (the costly counts kept small), both
//! refiners. Nothing may panic (the test profile checks integer overflow too); every pose a
//! step returns is within the contract's ranges (`Pose::validate`) with a finite score in
//! [0, 1], and a frame without foreground has no pose.
//!
//! `cargo test -p gaitrs-track --test fuzz` runs a few dozen sequences; `PROPTEST_CASES=2000`
//! (as `.ci/soak` does) runs a long search. Failures found are kept in
//! `proptest-regressions/fuzz.txt` and replayed first.

use gaitrs_body::{BodyModel, Camera, Facing, JOINT_COUNT, Joint, Pose, Projection};
use gaitrs_pef::{Observation, PefConfig};
use gaitrs_track::{Status, TrackConfig, Tracker};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

const W: usize = 96;
const H: usize = 80;

/// Cases per property: `PROPTEST_CASES`, else `default`.
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    let regressions = FileFailurePersistence::Direct("proptest-regressions/fuzz.txt");
    ProptestConfig { cases, failure_persistence: Some(Box::new(regressions)), ..ProptestConfig::default() }
}

/// Angles within each joint's range, its bounds often.
fn angles() -> impl Strategy<Value = [f64; JOINT_COUNT]> {
    Joint::ALL.map(|joint| {
        let (min, max) = joint.range();
        prop_oneof![Just(min), Just(max), Just(0.0), min..=max]
    })
}

/// One `w × h` frame's (mask, edges): a rendered body (any pose, facing, and model), noise,
/// nothing, everything, a block.
fn frame(w: usize, h: usize) -> impl Strategy<Value = Frame> {
    let n = w * h;
    let (fw, fh) = (w as f64, h as f64);
    let body =
        (8.0..120.0f64, 0.3..=3.0f64, -0.5 * fw..1.5 * fw, -0.2 * fh..1.5 * fh, angles(), any::<bool>())
            .prop_map(move |(stature, width, x, y, angles, right)| {
                let model = BodyModel::new(stature, width).unwrap();
                let facing = if right { Facing::Right } else { Facing::Left };
                let camera = Camera::new(w, h).unwrap();
                let projection = Projection::render(&model, &Pose { x, y, angles }, &camera, facing);
                (projection.mask(), projection.edges())
            });
    let block = (0..w, 0..h, 1..=w, 1..=h).prop_map(move |(x, y, bw, bh)| {
        let mut mask = vec![0; n];
        for row in y..(y + bh).min(h) {
            mask[row * w + x..row * w + (x + bw).min(w)].fill(255);
        }
        (mask.clone(), mask)
    });
    prop_oneof![
        3 => body,
        1 => (proptest::collection::vec(any::<u8>(), n), proptest::collection::vec(any::<u8>(), n)),
        1 => Just((vec![0; n], vec![0; n])),
        1 => Just((vec![255; n], vec![255; n])),
        1 => Just((vec![255; n], vec![0; n])),
        1 => block,
    ]
}

/// A frame's (mask, edges).
type Frame = (Vec<u8>, Vec<u8>);

/// A sequence of `1..frames` frames of one size: mostly the tracker's usual 96 × 80, else
/// anything from one pixel to 200 a side.
fn sequence(frames: usize) -> impl Strategy<Value = (usize, usize, Vec<Frame>)> {
    let side = || prop_oneof![1..=8usize, 8..=200usize];
    prop_oneof![3 => Just((W, H)), 1 => (side(), side())]
        .prop_flat_map(move |(w, h)| (Just(w), Just(h), proptest::collection::vec(frame(w, h), 1..frames)))
}

/// A configuration anywhere within its bounds, the counts that multiply the work kept small.
fn track_config() -> impl Strategy<Value = TrackConfig> {
    let real = |low: f64, high: f64| prop_oneof![Just(low), Just(high), low..=high];
    let pef =
        (1.0..=120.0f64, 0.0..=120.0f64, 0.0..=1.0f64, 0.0..=1.0f64).prop_map(|(mu, rho, arm, body)| {
            PefConfig { mu, rho, alpha_arm: arm, alpha_body: body, ..PefConfig::default() }
        });
    (
        (0..=4u32, real(0.0, 10.0), real(0.0, 10.0), real(0.0, 1.0), 0..=12u32, real(0.0, 45.0), 0..=4u32),
        (any::<bool>(), 1..=3u32, 0..=3u32, real(0.0, 1.0), real(0.0, 100.0), real(0.0, 1.0), any::<bool>()),
        (
            prop_oneof![3 => Just(0u32), 1 => 1..=24u32],
            1..=3u32,
            real(0.0, 90.0),
            real(0.0, 10.0),
            pef,
            real(0.0, 3.0),
        ),
    )
        .prop_map(|(a, b, c)| {
            let (search_radius, gamma, epsilon, delta, max_iterations, polish_step, polish_rounds) = a;
            let (mirror_far_arm, passes, arm_passes, failure_score, failure_ratio, arm_rhythm, cut_rhythm) =
                b;
            let (particles, particle_layers, particle_spread, coverage_weight, pef, change_window) = c;
            TrackConfig {
                search_radius,
                gamma,
                epsilon,
                delta,
                max_iterations,
                polish_step,
                polish_rounds,
                mirror_far_arm,
                passes,
                arm_passes,
                failure_score,
                failure_ratio,
                arm_rhythm,
                cut_rhythm,
                coverage_weight,
                change_window,
                particles,
                particle_layers,
                particle_spread,
                pef,
            }
        })
}

proptest! {
    #![proptest_config(config(32))]

    /// Whatever the frames, model, key poses and configuration: no panic, and every pose is
    /// valid with a score in [0, 1].
    #[test]
    fn every_step_gives_a_valid_pose_or_none(
        (width, height, frames) in sequence(5),
        stature in prop_oneof![8.0..150.0f64, 8.0..=20000.0f64], build in 0.3..=3.0f64,
        key_poses in proptest::collection::vec(angles(), 1..4),
        config in track_config(),
        start in proptest::option::of((-50.0..150.0f64, -50.0..150.0f64, angles(), any::<bool>())),
    ) {
        config.validate().unwrap();
        let camera = Camera::new(width, height).unwrap();
        let model = BodyModel::new(stature, build).unwrap();
        let mut tracker = Tracker::new(model, &camera, config, key_poses).unwrap();
        for (i, (mask, edges)) in frames.iter().enumerate() {
            let observation = Observation::new(mask, edges, width, height, config.pef.mu).unwrap();
            let step = match (i, start) {
                (0, Some((x, y, angles, right))) => {
                    let facing = if right { Facing::Right } else { Facing::Left };
                    tracker.start(Pose { x, y, angles }, facing, &observation)
                }
                _ => tracker.step(&observation),
            };
            if let Some(pose) = step.pose {
                prop_assert_eq!(pose.validate(), Ok(()), "{:?}", pose);
                let score = step.score.expect("a pose has a score");
                prop_assert!((0.0..=1.0).contains(&score), "S = {}", score);
            } else {
                prop_assert_eq!(step.score, None);
            }
            if observation.foreground_area() == 0 {
                prop_assert_eq!(step.status, Status::NoPerson);
            }
        }
    }

    /// A tracker's state, restored into a fresh tracker, continues exactly as the original.
    #[test]
    fn a_restored_tracker_continues_exactly(
        frames in proptest::collection::vec(frame(W, H), 2..4), config in track_config(),
        key_poses in proptest::collection::vec(angles(), 1..3),
    ) {
        let (model, camera) = (BodyModel::new(50.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
        let observe = |(mask, edges): &Frame| Observation::new(mask, edges, W, H, config.pef.mu).unwrap();
        let mut original = Tracker::new(model.clone(), &camera, config, key_poses.clone()).unwrap();
        original.step(&observe(&frames[0]));
        let (facing, history, rhythm) = original.state();
        let (history, rhythm) = (history, rhythm.clone());
        let mut copy = Tracker::new(model, &camera, config, key_poses).unwrap();
        copy.restore(facing, history, rhythm);
        for frame in &frames[1..] {
            let observation = observe(frame);
            let (a, b) = (original.step(&observation), copy.step(&observation));
            if config.particles == 0 {
                prop_assert_eq!(a, b);
            } else {
                prop_assert_eq!(a.pose.is_some(), b.pose.is_some()); // the cloud starts again
            }
        }
    }
}
