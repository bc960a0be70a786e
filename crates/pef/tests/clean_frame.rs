//! The PEF on a clean rendering of the model itself: the paper's Fig. 6 as a test, and the
//! forces pointing downhill.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Part, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation, PefConfig, Score};

const W: usize = 384;
const H: usize = 288;

fn walking_pose() -> Pose {
    let mut pose = Pose::standing(192.0, 150.0);
    let angles = [
        (Joint::HipL, -12.0),
        (Joint::KneeL, 10.0),
        (Joint::AnkleL, 6.0),
        (Joint::HipR, 22.0),
        (Joint::KneeR, 30.0),
        (Joint::AnkleR, -4.0),
        (Joint::ShoulderL, 22.0),
        (Joint::ElbowL, 30.0),
        (Joint::ShoulderR, -18.0),
        (Joint::ElbowR, 15.0),
    ];
    for (joint, angle) in angles {
        pose.set(joint, angle);
    }
    pose
}

/// A clean frame of the model at `pose`: its silhouette and its ideal edge map.
fn clean_frame(model: &BodyModel, pose: &Pose, camera: &Camera, facing: Facing) -> Observation {
    let projection = Projection::render(model, pose, camera, facing);
    Observation::new(&projection.mask(), &projection.edges(), W, H, PefConfig::default().mu).unwrap()
}

struct Scene {
    model: BodyModel,
    camera: Camera,
    truth: Pose,
    observation: Observation,
    evaluator: Evaluator,
    facing: Facing,
}

impl Scene {
    /// The walker facing image right: the right side is near.
    fn new() -> Scene {
        Scene::facing(Facing::Right)
    }

    fn facing(facing: Facing) -> Scene {
        let (model, camera, truth) =
            (BodyModel::new(200.0, 1.0).unwrap(), Camera::new(W, H).unwrap(), walking_pose());
        let observation = clean_frame(&model, &truth, &camera, facing);
        let evaluator = Evaluator::new(PefConfig::default()).unwrap();
        Scene { model, camera, truth, observation, evaluator, facing }
    }

    fn project(&self, pose: &Pose) -> Projection {
        Projection::render(&self.model, pose, &self.camera, self.facing)
    }

    fn body(&mut self, pose: &Pose) -> Score {
        let projection = self.project(pose);
        self.evaluator.load(&projection);
        self.evaluator.body(&self.observation, &projection, (0, 0))
    }
}

#[test]
fn the_true_pose_scores_zero_and_every_nearby_pose_more() {
    let mut scene = Scene::new();
    let truth = scene.truth;
    let at_truth = scene.body(&truth);
    assert!(at_truth.score < 1e-12, "S at the truth is {}", at_truth.score);
    for d in 1..=5 {
        for (dx, dy) in [(d, 0), (-d, 0), (0, d), (0, -d)] {
            let moved = Pose { x: truth.x + f64::from(dx), y: truth.y + f64::from(dy), ..truth };
            let s = scene.body(&moved).score;
            assert!(s > 0.01 * f64::from(d), "S = {s} moved by ({dx}, {dy})");
        }
    }
    for joint in Joint::ALL {
        for delta in [-15.0, -10.0, -5.0, -2.0, 2.0, 5.0, 10.0, 15.0] {
            let mut turned = truth;
            turned.set(joint, truth.get(joint) + delta);
            let s = scene.body(&turned).score;
            assert!(s > 1e-4, "S = {s} with {} off by {delta}°", joint.name());
        }
    }
}

/// S over the global position x (offsets −5 … 5 px) and the left hip (offsets −15 … 15°),
/// rows by hip offset.
fn surface(scene: &mut Scene) -> (Vec<i32>, Vec<i32>, Vec<Vec<f64>>) {
    let truth = scene.truth;
    let (xs, thighs): (Vec<i32>, Vec<i32>) = ((-5..=5).collect(), (-15..=15).collect());
    let grid = thighs
        .iter()
        .map(|&dt| {
            xs.iter()
                .map(|&dx| {
                    let mut pose = Pose { x: truth.x + f64::from(dx), ..truth };
                    pose.set(Joint::HipL, truth.get(Joint::HipL) + f64::from(dt));
                    scene.body(&pose).score
                })
                .collect()
        })
        .collect();
    (xs, thighs, grid)
}

/// The grid points lower than all their (up to eight) neighbours, as (hip offset, x offset).
fn local_minima(xs: &[i32], thighs: &[i32], grid: &[Vec<f64>]) -> Vec<(i32, i32)> {
    let mut minima = Vec::new();
    for (i, row) in grid.iter().enumerate() {
        for (j, &s) in row.iter().enumerate() {
            let neighbours =
                (-1i64..=1).flat_map(|a| (-1i64..=1).map(move |b| (a, b))).filter(|&d| d != (0, 0));
            let lowest = neighbours
                .filter_map(|(a, b)| grid.get((i as i64 + a) as usize)?.get((j as i64 + b) as usize))
                .all(|&other| s < other);
            if lowest {
                minima.push((thighs[i], xs[j]));
            }
        }
    }
    minima
}

/// The paper's Fig. 6: S over the global position x and the left thigh's angle is smooth,
/// with its one minimum at the truth. Facing image left, the left thigh is the near one.
#[test]
fn the_surface_over_x_and_the_near_left_thigh_has_one_minimum() {
    let (xs, thighs, grid) = surface(&mut Scene::facing(Facing::Left));
    assert_eq!(local_minima(&xs, &thighs, &grid), vec![(0, 0)], "local minima at (hip offset, x offset)");
}

/// Facing image right the left thigh is the far one: S still has its lowest point at the
/// truth and no other minimum while the thigh is in view, but where the thigh swings behind
/// the near leg (hip offsets past +10° here) S levels off, as occlusion must make it.
#[test]
fn the_surface_over_x_and_the_far_left_thigh_is_lowest_at_the_truth() {
    let (xs, thighs, grid) = surface(&mut Scene::facing(Facing::Right));
    let truth = grid[15][5];
    for (i, row) in grid.iter().enumerate() {
        for (j, &s) in row.iter().enumerate() {
            if (i, j) != (15, 5) {
                assert!(s > truth + 1e-3, "S = {s} at hip {:+}°, x {:+} px", thighs[i], xs[j]);
            }
        }
    }
    let in_view: Vec<_> = local_minima(&xs, &thighs, &grid).into_iter().filter(|(dt, _)| *dt <= 10).collect();
    assert_eq!(in_view, vec![(0, 0)]);
}

/// The step of about two pixels along `force`.
fn step_along(force: nalgebra::Vector2<f64>) -> (i64, i64) {
    let unit = force / force.norm() * 2.0;
    (unit.x.round() as i64, unit.y.round() as i64)
}

/// Which force of a score a check follows, and the error it should lower.
#[derive(Clone, Copy, Debug)]
enum Term {
    Boundary,
    Region,
}

impl Term {
    fn force(self, score: &Score) -> nalgebra::Vector2<f64> {
        match self {
            Term::Boundary => score.boundary_force,
            Term::Region => score.region_force,
        }
    }

    fn error(self, score: &Score) -> f64 {
        match self {
            Term::Boundary => score.boundary_error,
            Term::Region => score.region_error,
        }
    }
}

/// A limb turned off the truth about its joint, turned 2° further the way the torque of its
/// force about the joint says, has a lower error: what Algorithm 1 relies on.
#[test]
fn turning_a_limb_the_way_its_force_pushes_lowers_its_error() {
    let mut scene = Scene::new();
    let truth = scene.truth;
    let limbs = [
        (Part::ThighR, Joint::HipR),
        (Part::ShankR, Joint::KneeR),
        (Part::FootR, Joint::AnkleR),
        (Part::UpperArmR, Joint::ShoulderR),
        (Part::ForearmR, Joint::ElbowR),
        (Part::ShankL, Joint::KneeL),
        (Part::FootL, Joint::AnkleL),
    ];
    let mut checked = 0;
    for (part, joint) in limbs {
        for delta in [-10.0, -6.0, 6.0, 10.0] {
            let mut off = truth;
            off.set(joint, truth.get(joint) + delta);
            let projection = scene.project(&off);
            scene.evaluator.load(&projection);
            let before = scene.evaluator.part(&scene.observation, &projection, part, (0, 0));
            for term in [Term::Boundary, Term::Region] {
                let force = term.force(&before);
                if term.error(&before) == 0.0 || force.norm() < 1e-9 {
                    continue;
                }
                // Algorithm 1's rule: the force acts at the centroid and its component across the
                // part's axis turns the part about its joint. Skip a force nearly along the axis.
                let axis = projection.part(part).axis();
                let across = axis.perp(&force);
                if across.abs() < 0.2 * force.norm() {
                    continue;
                }
                let turns = [2.0, -2.0].map(|step| {
                    let mut pose = off;
                    pose.set(joint, off.get(joint) + step);
                    pose
                });
                let sense = |pose: &Pose| {
                    axis.perp(&(scene.project(pose).part(part).centroid() - projection.part(part).centroid()))
                };
                let turned = if sense(&turns[0]).signum() == across.signum() { turns[0] } else { turns[1] };
                let after_projection = scene.project(&turned);
                scene.evaluator.load(&after_projection);
                let after = scene.evaluator.part(&scene.observation, &after_projection, part, (0, 0));
                assert!(
                    term.error(&after) < term.error(&before),
                    "{} with {} off by {delta}°: {term:?} error {} → {} turning along {force:?}",
                    part.name(),
                    joint.name(),
                    term.error(&before),
                    term.error(&after)
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "only {checked} steps checked");
}

/// Moving a trunk part two pixels along its boundary force lowers its boundary error, and
/// along its region force its region error.
#[test]
fn moving_the_trunk_along_its_force_lowers_its_error() {
    let mut scene = Scene::new();
    let truth = scene.truth;
    let mut checked = 0;
    for part in [Part::Head, Part::UpperTorso, Part::LowerTorso] {
        for (dx, dy) in [(3.0, 0.0), (-3.0, 0.0), (0.0, 3.0), (0.0, -3.0), (2.0, -2.0), (-3.0, 2.0)] {
            let moved = scene.project(&Pose { x: truth.x + dx, y: truth.y + dy, ..truth });
            scene.evaluator.load(&moved);
            let before = scene.evaluator.part(&scene.observation, &moved, part, (0, 0));
            for term in [Term::Boundary, Term::Region] {
                if term.error(&before) == 0.0 {
                    continue;
                }
                let step = step_along(term.force(&before));
                let after = scene.evaluator.part(&scene.observation, &moved, part, step);
                assert!(
                    term.error(&after) < term.error(&before),
                    "{} moved ({dx}, {dy}): {term:?} error {} → {} along {step:?}",
                    part.name(),
                    term.error(&before),
                    term.error(&after)
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 24, "only {checked} steps checked");
}

/// Some parts taken together as the whole body is: over all parts the body's S exactly; with
/// the far arm misplaced, S over the other parts is that of a true pose, while the body's
/// counts the arm's misfit.
#[test]
fn a_subset_of_parts_is_scored_as_the_body_is() {
    let mut scene = Scene::new();
    let mut pose = scene.truth;
    pose.set(Joint::ShoulderL, 22.0 + 25.0);
    pose.set(Joint::ElbowL, 30.0 - 20.0);
    let projection = scene.project(&pose);
    scene.evaluator.load(&projection);
    let body = scene.evaluator.body(&scene.observation, &projection, (0, 0));
    assert_eq!(scene.evaluator.body_of(&scene.observation, &projection, &Part::ALL), body);
    let fitted: Vec<Part> =
        Part::ALL.into_iter().filter(|p| ![Part::UpperArmL, Part::ForearmL].contains(p)).collect();
    let without_arm = scene.evaluator.body_of(&scene.observation, &projection, &fitted);
    assert!(body.score > 0.02, "the misplaced far arm shows in the body's S: {}", body.score);
    assert!(without_arm.score < 0.005, "the other parts fit: {}", without_arm.score);
}

#[test]
fn the_region_alone_bounds_the_body_from_below() {
    let mut scene = Scene::new();
    let alpha = PefConfig::default().alpha_body;
    for (dx, hip) in [(0.0, 0.0), (6.0, 0.0), (0.0, 25.0), (-40.0, -20.0), (150.0, 10.0)] {
        let mut pose = scene.truth;
        pose.x += dx;
        pose.set(Joint::HipR, pose.get(Joint::HipR) + hip);
        let projection = scene.project(&pose);
        let region = scene.evaluator.body_region(&scene.observation, &projection);
        let body = scene.body(&pose);
        // The same region as the body's own, and α E_r at most its S; the evaluation not counted.
        assert_eq!((region.error(), region.area), (body.region_error, body.area), "dx {dx}, hip {hip}");
        assert!(
            alpha * region.error() <= body.score,
            "dx {dx}, hip {hip}: {} > {}",
            alpha * region.error(),
            body.score
        );
        if dx != 0.0 || hip != 0.0 {
            assert!(alpha * region.error() > 0.5 * body.score.min(0.2), "a loose bound: dx {dx}, hip {hip}");
        }
    }
    assert_eq!(scene.evaluator.evaluations(), 5);
}
