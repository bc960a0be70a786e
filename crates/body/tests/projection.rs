//! The rendered body against slow references: the geometry of each part, occlusion,
//! mirroring and stature.

use gaitrs_body::{
    BACKGROUND, BodyModel, Camera, Direction, Facing, Joint, JointZones, Part, PartGeometry, Pose,
    Projection, Skeleton, painter_order,
};
use nalgebra::{Point2, Point3, Vector3};

fn walking_pose(x: f64, y: f64) -> Pose {
    let mut pose = Pose::standing(x, y);
    let angles = [(Joint::HipL, -12.0), (Joint::KneeL, 8.0), (Joint::AnkleL, 6.0)]
        .into_iter()
        .chain([(Joint::HipR, 22.0), (Joint::KneeR, 48.0), (Joint::AnkleR, -4.0)])
        .chain([(Joint::ShoulderL, 18.0), (Joint::ElbowL, 30.0)])
        .chain([(Joint::ShoulderR, -15.0), (Joint::ElbowR, 12.0)]);
    for (joint, angle) in angles {
        pose.set(joint, angle);
    }
    pose
}

/// Distance from the camera ray through pixel `(u, v)` to the capped cone of `geometry`
/// minus nothing: negative when the ray passes through the part. The hull of two balls is
/// the union of the balls interpolated between them, and the distance from a line to a
/// moving centre less a linear radius is convex in the interpolation parameter.
fn ray_gap(camera: &Camera, skeleton: &Skeleton, part: Part, geometry: &PartGeometry, u: f64, v: f64) -> f64 {
    let (cx, cy) = camera.principal_point();
    let ray = Vector3::new(u - cx, v - cy, camera.focal()).normalize();
    let (a, b) = (skeleton.point(part, &geometry.start), skeleton.point(part, &geometry.end));
    let gap = |t: f64| {
        let centre: Point3<f64> = a + (b - a) * t;
        let along = centre.coords.dot(&ray);
        (centre.coords - ray * along).norm()
            - (geometry.start_radius + (geometry.end_radius - geometry.start_radius) * t)
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if gap(m1) < gap(m2) { hi = m2 } else { lo = m1 }
    }
    gap(0.0).min(gap(1.0)).min(gap((lo + hi) / 2.0))
}

/// Whether pixel `(u, v)` may see the part at all: it lies within the image of a ball
/// around the whole part, grown by a pixel.
fn within_bounding_ball(
    camera: &Camera,
    skeleton: &Skeleton,
    part: Part,
    geometry: &PartGeometry,
    u: f64,
    v: f64,
) -> bool {
    let (a, b) = (skeleton.point(part, &geometry.start), skeleton.point(part, &geometry.end));
    let centre = nalgebra::center(&a, &b);
    let radius = (b - a).norm() / 2.0 + geometry.start_radius.max(geometry.end_radius);
    let image = camera.project(&centre);
    let image_radius = camera.focal() * radius / (centre.z - radius) * 1.2 + 1.0;
    (image - Point2::new(u, v)).norm() <= image_radius
}

/// The projection's parts agree pixel by pixel with rays cast against the 3-D shapes, drawn
/// far to near, except within a fraction of a pixel of an outline, where the disc that each
/// sphere projects to differs from its exact (slightly elliptical) perspective image.
#[test]
fn labels_match_rays_cast_against_the_three_dimensional_parts() {
    let camera = Camera::new(384, 288).unwrap();
    let model = BodyModel::new(220.0, 1.1).unwrap();
    for facing in Facing::BOTH {
        let pose = walking_pose(191.5, 150.0);
        let projection = Projection::render(&model, &pose, &camera, facing);
        let pelvis = camera.pelvis_position(pose.x, pose.y, model.hip_half_spacing());
        let skeleton = Skeleton::new(&model, &pose, facing, pelvis);
        let (mut checked, mut near_outline) = (0, 0);
        // Every pixel of the person's box and a margin around it.
        for v in 20..280 {
            for u in 110..275 {
                let (uf, vf) = (u as f64, v as f64);
                let mut expected = None;
                let mut ambiguous = false;
                for part in painter_order(facing) {
                    if !within_bounding_ball(&camera, &skeleton, part, model.geometry(part), uf, vf) {
                        continue;
                    }
                    let gap = ray_gap(&camera, &skeleton, part, model.geometry(part), uf, vf);
                    let outline = projection.part(part).cone().signed_distance(&Point2::new(uf, vf));
                    ambiguous |= outline.abs() < 0.6;
                    if gap <= 0.0 {
                        expected = Some(part);
                    }
                }
                let got = projection.label(u, v);
                if ambiguous {
                    near_outline += usize::from(got != expected);
                    continue;
                }
                checked += 1;
                assert_eq!(got, expected, "pixel ({u}, {v}) facing {facing:?}");
            }
        }
        assert!(checked > 40_000, "checked {checked} pixels");
        assert!(near_outline < 150, "{near_outline} pixels near an outline differ");
    }
}

/// Mirroring the image of a walker facing right gives the walker facing left with the
/// sides' angles exchanged: the near side is then the left one.
#[test]
fn facing_left_mirrors_facing_right() {
    let camera = Camera::new(384, 288).unwrap();
    let model = BodyModel::new(180.0, 1.0).unwrap();
    let (cx, _) = camera.principal_point();
    let pose = walking_pose(cx, 140.0);
    let mut swapped = pose;
    for (l, r) in [(Joint::HipL, Joint::HipR), (Joint::KneeL, Joint::KneeR), (Joint::AnkleL, Joint::AnkleR)]
        .into_iter()
        .chain([(Joint::ShoulderL, Joint::ShoulderR), (Joint::ElbowL, Joint::ElbowR)])
    {
        swapped.set(l, pose.get(r));
        swapped.set(r, pose.get(l));
    }
    let right = Projection::render(&model, &pose, &camera, Facing::Right);
    let left = Projection::render(&model, &swapped, &camera, Facing::Left);
    let opposite = |part: Part| match part.name().rsplit_once('_') {
        Some((stem, "l")) => format!("{stem}_r"),
        Some((stem, "r")) => format!("{stem}_l"),
        _ => part.name().to_string(),
    };
    let mut body = 0;
    for v in 0..camera.height() {
        for u in 0..camera.width() {
            let mirrored = left.label(camera.width() - 1 - u, v);
            assert_eq!(
                right.label(u, v).map(opposite),
                mirrored.map(|p| p.name().to_string()),
                "pixel ({u}, {v})"
            );
            body += usize::from(mirrored.is_some());
        }
    }
    assert!(body > 3_000, "only {body} body pixels");
}

/// The rows a part's region reaches: `(first, last)`.
fn rows(projection: &Projection, part: Part) -> (usize, usize) {
    let rows: Vec<usize> = projection.part(part).region().clipped(384, 288).map(|(y, _, _)| y).collect();
    (rows[0], *rows.last().unwrap())
}

#[test]
fn a_standing_pose_is_as_tall_as_the_stature() {
    for stature in [100.0, 163.0, 250.0] {
        // Seen from afar every part is at the same scale: the mask is the stature tall.
        let distant = Camera::with_intrinsics(384, 288, 1.0e6, 191.5, 143.5).unwrap();
        let model = BodyModel::new(stature, 1.0).unwrap();
        let pose = Pose::standing(191.5, 143.5 - 0.03 * stature);
        let labels = Projection::render(&model, &pose, &distant, Facing::Right).labels();
        let body_rows: Vec<usize> =
            (0..288).filter(|&v| (0..384).any(|u| labels[v * 384 + u] != BACKGROUND)).collect();
        let height = (body_rows.last().unwrap() - body_rows[0] + 1) as f64;
        assert!((height - stature).abs() <= 1.0, "stature {stature}: {height} rows");

        // Through a normal lens the near foot reaches lower and the far foot less low, by
        // the same amount: the walking plane, midway, is the stature below the head.
        let camera = Camera::new(384, 288).unwrap();
        let projection = Projection::render(&model, &pose, &camera, Facing::Right);
        let top = rows(&projection, Part::Head).0 as f64;
        let (near, far) = (rows(&projection, Part::FootR).1 as f64, rows(&projection, Part::FootL).1 as f64);
        assert!(near > far, "the near foot is lower");
        assert!(
            ((near + far) / 2.0 - top + 1.0 - stature).abs() <= 1.0,
            "stature {stature}: {top}..{near}/{far}"
        );
    }
}

#[test]
fn outlines_are_visible_and_normals_point_outward() {
    let camera = Camera::new(384, 288).unwrap();
    let model = BodyModel::new(200.0, 1.0).unwrap();
    let projection = Projection::render(&model, &walking_pose(170.0, 150.0), &camera, Facing::Right);
    for part in Part::ALL {
        let image = projection.part(part);
        for pixel in &projection.boundary(part) {
            let (x, y) = (pixel.x as usize, pixel.y as usize);
            assert_eq!(projection.label(x, y), Some(part), "{} outline pixel hidden", part.name());
            let centre = Point2::new(x as f64, y as f64);
            let outside = centre + image.cone().outward_normal(&centre) * 1.5;
            assert!(!image.cone().contains(&outside), "{} normal points inward", part.name());
            assert_eq!(pixel.direction, Direction::nearest(image.cone().outward(&centre)));
            let zones = JointZones::of(&projection, part);
            assert!(!zones.covers(&projection, x as i64, y as i64), "{} outline inside a joint", part.name());
        }
    }
    // Only its own foot, drawn after it, covers any of the near shank.
    let near = projection.part(Part::ShankR);
    for (y, x0, x1) in near.region().clipped(384, 288) {
        for x in x0..=x1 {
            assert!(matches!(projection.label(x, y), Some(Part::ShankR | Part::FootR)));
        }
    }
    assert!(projection.visible_area(Part::ShankR) * 10 > near.area() * 9);
    assert!(
        projection.boundary(Part::ShankR).len() > 60,
        "{} outline pixels",
        projection.boundary(Part::ShankR).len()
    );
    // Standing, the near shank hides most of the far one, which is slightly smaller.
    let standing = Projection::render(&model, &Pose::standing(170.0, 150.0), &camera, Facing::Right);
    let (near, far) = (standing.part(Part::ShankR), standing.part(Part::ShankL));
    assert!(far.area() < near.area());
    assert!(
        standing.visible_area(Part::ShankL) * 4 < far.area(),
        "{} of {} far shank pixels visible",
        standing.visible_area(Part::ShankL),
        far.area()
    );
}

#[test]
fn redrawing_a_projection_equals_a_fresh_one() {
    let camera = Camera::new(352, 240).unwrap();
    let model = BodyModel::new(150.0, 0.9).unwrap();
    let mut reused = Projection::new(&camera);
    reused.draw(&model, &walking_pose(60.0, 120.0), Facing::Left);
    reused.draw(&model, &walking_pose(250.0, 110.0), Facing::Right);
    let fresh = Projection::render(&model, &walking_pose(250.0, 110.0), &camera, Facing::Right);
    assert_eq!(reused.labels(), fresh.labels());
    for part in Part::ALL {
        assert_eq!(reused.boundary(part), fresh.boundary(part));
        assert_eq!(reused.part(part).centroid(), fresh.part(part).centroid());
    }
}

#[test]
fn redrawing_the_parts_a_joint_turns_equals_drawing_them_all() {
    let camera = Camera::new(352, 240).unwrap();
    let model = BodyModel::new(150.0, 0.9).unwrap();
    for facing in [Facing::Right, Facing::Left] {
        let mut pose = walking_pose(170.0, 110.0);
        let mut redrawn = Projection::render(&model, &pose, &camera, facing);
        for (joint, change) in
            [(Joint::HipL, 12.0), (Joint::KneeR, -9.0), (Joint::AnkleL, 7.0), (Joint::ShoulderR, 20.0)]
        {
            pose.set(joint, pose.get(joint) + change);
            redrawn.redraw(&model, &pose, joint.part().subtree());
            let fresh = Projection::render(&model, &pose, &camera, facing);
            assert_eq!(redrawn.landmarks(), fresh.landmarks(), "{joint:?} facing {facing:?}");
            assert_eq!(redrawn.labels(), fresh.labels(), "{joint:?} facing {facing:?}");
            for part in Part::ALL {
                assert_eq!(redrawn.part(part).centroid(), fresh.part(part).centroid(), "{part:?}");
            }
        }
        // A moved pelvis moves every frame, whatever parts are named.
        pose.x += 3.0;
        redrawn.redraw(&model, &pose, &Part::ALL);
        assert_eq!(redrawn.landmarks(), Projection::render(&model, &pose, &camera, facing).landmarks());
    }
}

#[test]
fn a_body_partly_outside_the_image_renders_what_is_inside() {
    let camera = Camera::new(100, 80).unwrap();
    let model = BodyModel::new(200.0, 1.0).unwrap();
    let projection = Projection::render(&model, &walking_pose(-30.0, 40.0), &camera, Facing::Right);
    let body = projection.labels().iter().filter(|&&l| l != BACKGROUND).count();
    assert!(body > 100, "{body} pixels");
    let gone = Projection::render(&model, &walking_pose(-5000.0, 40.0), &camera, Facing::Right);
    assert!(gone.labels().iter().all(|&l| l == BACKGROUND));
    assert_eq!(gone.part(Part::Head).area(), 0);
}

mod outlines {
    use super::walking_pose;
    use gaitrs_body::{
        BodyModel, Camera, Direction, Facing, Joint, JointZones, Outlines, Part, Pose, Projection,
    };
    use nalgebra::Point2;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// All outlines at once, near to far over a coverage bitmap, equal each part's from its
        /// covering runs.
        #[test]
        fn outlines_at_once_equal_outlines_part_by_part(
            x in -60.0..440.0f64, y in 40.0..250.0f64, stature in 60.0..260.0f64,
            angles in proptest::collection::vec(-25.0..60.0f64, 10), left in any::<bool>(),
        ) {
            let camera = Camera::new(384, 288).unwrap();
            let model = BodyModel::new(stature, 1.0).unwrap();
            let mut pose = Pose::standing(x, y);
            for (joint, angle) in Joint::ALL.iter().zip(angles) {
                pose.set(*joint, angle);
            }
            let facing = if left { Facing::Left } else { Facing::Right };
            let projection = Projection::render(&model, &pose, &camera, facing);
            // Extracted before from another pose, as the evaluator's are, scratch and all.
            let mut outlines = Outlines::new();
            outlines.extract(&Projection::render(&model, &walking_pose(192.0, 140.0), &camera, Facing::Left));
            outlines.extract(&projection);
            for part in Part::ALL {
                let expected = projection.boundary(part);
                prop_assert_eq!(outlines.part(part), expected.as_slice(), "{}", part.name());
            }
        }

        /// A visible outline is, pixel by pixel, what its definition says.
        #[test]
        fn visible_outlines_are_the_pixels_the_definition_names(
            x in -60.0..440.0f64, y in 40.0..250.0f64, stature in 60.0..260.0f64,
            angles in proptest::collection::vec(-25.0..60.0f64, 10), left in any::<bool>(),
        ) {
            let camera = Camera::new(384, 288).unwrap();
            let model = BodyModel::new(stature, 1.0).unwrap();
            let mut pose = Pose::standing(x, y);
            for (joint, angle) in Joint::ALL.iter().zip(angles) {
                pose.set(*joint, angle);
            }
            let facing = if left { Facing::Left } else { Facing::Right };
            let projection = Projection::render(&model, &pose, &camera, facing);
            for part in Part::ALL {
                let (image, zones) = (projection.part(part), JointZones::of(&projection, part));
                let inside = |u: i64, v: i64| image.region().contains(u, v);
                let mut expected = Vec::new();
                for v in 0..288i64 {
                    for u in 0..384i64 {
                        let on_outline =
                            inside(u, v) && [(u - 1, v), (u + 1, v), (u, v - 1), (u, v + 1)].iter().any(|&(a, b)| !inside(a, b));
                        if on_outline && !projection.is_hidden(part, u, v) && !zones.covers(&projection, u, v) {
                            let direction = Direction::nearest(image.cone().outward(&Point2::new(u as f64, v as f64)));
                            expected.push((u as u32, v as u32, direction));
                        }
                    }
                }
                let got: Vec<_> = projection.boundary(part).iter().map(|p| (p.x, p.y, p.direction)).collect();
                prop_assert_eq!(got, expected, "{}", part.name());
            }
        }
    }
}
