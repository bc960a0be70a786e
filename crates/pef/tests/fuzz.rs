//! Fuzzing the pose evaluation function, with proptest: random masks and edge maps (any bytes,
//! all off, all on, blocks, a rendered body; 1 pixel to a few hundred a side), μ anywhere (NaN
//! and infinity too, for the observation), bodies of any stature and build at any position and
//! joint angle through cameras of any focal length and principal point the API accepts, scored
//! at any shift. Nothing may panic (the test profile checks integer overflow too), and every
//! score lies in [0, 1] with finite errors and forces.
//!
//! `cargo test -p gaitrs-pef --test fuzz` runs a few dozen cases per property;
//! `PROPTEST_CASES=20000` (as `.ci/soak` does) runs a long search. Failures found are kept in
//! `proptest-regressions/fuzz.txt` and replayed first.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation, PefConfig, Score};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// Cases per property: `PROPTEST_CASES`, else `default`.
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    let regressions = FileFailurePersistence::Direct("proptest-regressions/fuzz.txt");
    ProptestConfig { cases, failure_persistence: Some(Box::new(regressions)), ..ProptestConfig::default() }
}

/// Image content: random bytes, all 0, all 255, a block, sparse dots.
fn image(width: usize, height: usize) -> impl Strategy<Value = Vec<u8>> {
    let n = width * height;
    prop_oneof![
        proptest::collection::vec(any::<u8>(), n),
        Just(vec![0; n]),
        Just(vec![255; n]),
        (0..width, 0..height, 1..=width, 1..=height, any::<u8>()).prop_map(move |(x, y, w, h, value)| {
            let mut pixels = vec![0; n];
            for row in y..(y + h).min(height) {
                for col in x..(x + w).min(width) {
                    pixels[row * width + col] = value.max(1);
                }
            }
            pixels
        }),
        proptest::collection::vec(0..n, 0..8).prop_map(move |dots| {
            let mut pixels = vec![0; n];
            dots.into_iter().for_each(|i| pixels[i] = 1);
            pixels
        }),
    ]
}

/// A frame's (width, height, mask, edges).
fn frame() -> impl Strategy<Value = (usize, usize, Vec<u8>, Vec<u8>)> {
    let side = prop_oneof![1..=4usize, 1..=64usize, 64..=300usize];
    (side.clone(), side).prop_flat_map(|(w, h)| (Just(w), Just(h), image(w, h), image(w, h)))
}

/// A pose anywhere the API accepts: position within ±10⁶ px (mostly near the image), every
/// angle within its range.
fn pose() -> impl Strategy<Value = Pose> {
    let position = prop_oneof![-100.0..400.0f64, -1.0e6..1.0e6f64];
    let angles = Joint::ALL.map(|joint| {
        let (min, max) = joint.range();
        prop_oneof![Just(min), Just(max), min..=max]
    });
    (position.clone(), position, angles).prop_map(|(x, y, angles)| Pose { x, y, angles })
}

/// A body model of any stature and build the API accepts.
fn model() -> impl Strategy<Value = BodyModel> {
    (prop_oneof![8.0..400.0f64, 8.0..=20000.0f64], 0.3..=3.0f64)
        .prop_map(|(s, w)| BodyModel::new(s, w).unwrap())
}

/// A camera for a `width × height` frame: default, or any focal length and principal point
/// the API accepts.
fn camera(width: usize, height: usize) -> impl Strategy<Value = Camera> {
    let (w, h) = (width as f64, height as f64);
    prop_oneof![
        Just(Camera::new(width, height).unwrap()),
        (1.0..=1.0e7f64, -w..=2.0 * w, -h..=2.0 * h)
            .prop_map(move |(f, cx, cy)| Camera::with_intrinsics(width, height, f, cx, cy).unwrap()),
    ]
}

/// A PEF configuration anywhere in its valid ranges, bounds included.
fn pef_config() -> impl Strategy<Value = PefConfig> {
    let unit = || prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64];
    (
        prop_oneof![Just(1.0), Just(120.0), 1.0..=120.0f64],
        prop_oneof![Just(0.0), Just(120.0), 0.0..=120.0f64],
        unit(),
        unit(),
        unit(),
        unit(),
    )
        .prop_map(|(mu, rho, alpha_arm, alpha_leg, alpha_trunk, alpha_body)| PefConfig {
            mu,
            rho,
            alpha_arm,
            alpha_leg,
            alpha_trunk,
            alpha_body,
        })
}

fn assert_score(score: &Score) -> Result<(), TestCaseError> {
    prop_assert!((0.0..=1.0).contains(&score.score), "S = {}", score.score);
    prop_assert!((0.0..=1.0).contains(&score.region_error), "E_r = {}", score.region_error);
    prop_assert!(score.boundary_error.is_finite() && score.boundary_error >= 0.0);
    for force in [score.force, score.boundary_force, score.region_force] {
        prop_assert!(force.x.is_finite() && force.y.is_finite(), "force {force:?}");
    }
    prop_assert!(score.matched_pixels <= score.boundary_pixels);
    Ok(())
}

proptest! {
    #![proptest_config(config(48))]

    /// Any bytes and any μ, infinity included: an observation; an error for a NaN μ or a buffer
    /// of the wrong length; never a panic.
    #[test]
    fn an_observation_takes_any_frame_and_any_mu(
        (width, height, mask, edges) in frame(),
        mu in prop_oneof![any::<f64>(), Just(f64::NAN), Just(f64::INFINITY), -1.0..300.0f64],
        cut in 0..3usize,
    ) {
        let made = Observation::new(&mask, &edges, width, height, mu);
        prop_assert_eq!(made.is_ok(), !mu.is_nan());
        let Ok(observation) = made else { return Ok(()) };
        prop_assert_eq!((observation.width(), observation.height()), (width, height));
        let on = mask.iter().filter(|&&m| m != 0).count() as u64;
        prop_assert_eq!(observation.foreground_area(), on);
        if let Some((cx, cy)) = observation.foreground_centroid() {
            prop_assert!(cx.is_finite() && cy.is_finite());
        }
        let short = &edges[..edges.len().saturating_sub(cut)];
        prop_assert_eq!(Observation::new(&mask, short, width, height, mu).is_ok(), cut == 0);
    }

    /// Any body, anywhere, through any camera, against any frame: scores in [0, 1], finite
    /// forces, for the whole body and every part.
    #[test]
    fn every_score_lies_in_zero_one_with_finite_forces(
        ((width, height, mask, edges), camera) in frame().prop_flat_map(|f| {
            let (w, h) = (f.0, f.1);
            (Just(f), camera(w, h))
        }),
        model in model(), pose in pose(), right in any::<bool>(), config in pef_config(),
    ) {
        let observation = Observation::new(&mask, &edges, width, height, config.mu).unwrap();
        let facing = if right { Facing::Right } else { Facing::Left };
        let projection = Projection::render(&model, &pose, &camera, facing);
        let evaluation = Evaluator::new(config).unwrap().evaluate(&observation, &projection);
        assert_score(&evaluation.body)?;
        for part in &evaluation.parts {
            assert_score(part)?;
        }
    }

    /// The position search's whole-pixel shifts, however far: in [0, 1] too.
    #[test]
    fn a_shifted_body_scores_in_zero_one(
        (width, height, mask, edges) in frame(), model in model(), pose in pose(),
        shift in (prop_oneof![-20i64..20, -(1i64 << 40)..(1i64 << 40)], prop_oneof![-20i64..20, -(1i64 << 40)..(1i64 << 40)]),
    ) {
        let camera = Camera::new(width, height).unwrap();
        let observation = Observation::new(&mask, &edges, width, height, PefConfig::default().mu).unwrap();
        let projection = Projection::render(&model, &pose, &camera, Facing::Right);
        let mut evaluator = Evaluator::new(PefConfig::default()).unwrap();
        evaluator.load(&projection);
        assert_score(&evaluator.body(&observation, &projection, shift))?;
        for part in gaitrs_body::Part::ALL {
            assert_score(&evaluator.part(&observation, &projection, part, shift))?;
        }
    }
}

/// The hostile frames a fuzzer finds first, kept as plain tests: one pixel, a one-pixel line at
/// the largest side, a frame all on.
#[test]
fn the_smallest_and_thinnest_frames_score_in_zero_one() {
    let model = BodyModel::new(200.0, 1.0).unwrap();
    for (width, height) in [(1, 1), (16384, 1), (1, 16384), (300, 300)] {
        let on = vec![255; width * height];
        let observation = Observation::new(&on, &on, width, height, 10.0).unwrap();
        let camera = Camera::new(width, height).unwrap();
        let pose = Pose::standing(width as f64 / 2.0, height as f64 / 2.0);
        let projection = Projection::render(&model, &pose, &camera, Facing::Left);
        let evaluation = Evaluator::new(PefConfig::default()).unwrap().evaluate(&observation, &projection);
        assert!((0.0..=1.0).contains(&evaluation.body.score), "{width}x{height}: {}", evaluation.body.score);
    }
}
