//! Projection of a posed body model into the image: per-part regions, outlines, centroids and
//! axes, and occlusion between parts.
//!
//! Parts are drawn far to near (painter's order): the far arm, the far leg, the torso, neck
//! and head, the near leg, the near arm. Each part lies in a plane of constant depth, so this
//! order is exact for every pose, and a pixel of a part is hidden exactly when a part later
//! in the order covers it. A label image is only made when asked for.

use nalgebra::{Point2, Vector2};

use crate::camera::Camera;
use crate::cone::ProjectedCone;
use crate::direction::Direction;
use crate::kinematics::Skeleton;
use crate::landmarks::Landmarks;
use crate::model::BodyModel;
use crate::part::{PART_COUNT, Part};
use crate::pose::{Facing, Pose};
use crate::raster::Spans;

/// Label of background pixels in a label image; part `p` is labelled `p.index() + 1`.
pub const BACKGROUND: u8 = 0;

/// A pixel on a part's visible outline and the grid direction nearest the outward normal of
/// the outline there (see [`ProjectedCone::outward_direction`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoundaryPixel {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// The grid direction nearest the outward normal.
    pub direction: Direction,
}

/// One part's image.
#[derive(Debug, Clone)]
pub struct PartProjection {
    cone: ProjectedCone,
    joint: Point2<f64>,
    region: Spans,
    /// The image's width and height, which the region's moments are taken within.
    image: (usize, usize),
}

impl Default for PartProjection {
    fn default() -> Self {
        let origin = Point2::origin();
        PartProjection {
            cone: ProjectedCone::new(origin, origin, 0.0, 0.0),
            joint: origin,
            region: Spans::default(),
            image: (0, 0),
        }
    }
}

impl PartProjection {
    /// The part's outline: the convex hull of its two end discs.
    pub fn cone(&self) -> &ProjectedCone {
        &self.cone
    }

    /// The part's filled region: every pixel inside its outline, occluded or not (rows reach
    /// one past the image; clip with [`Spans::clipped`]).
    pub fn region(&self) -> &Spans {
        &self.region
    }

    /// The image of the part's proximal joint, the pivot of its joint angle.
    pub fn joint(&self) -> Point2<f64> {
        self.joint
    }

    /// Unit vector along the part's image axis, proximal to distal.
    pub fn axis(&self) -> Vector2<f64> {
        self.cone.axis()
    }

    /// The projected length `L` of the part's axis, pixels.
    pub fn length(&self) -> f64 {
        self.cone.length()
    }

    /// Number of image pixels in the filled region (counted on each call: a draw does not pay
    /// for what only some of its callers ask).
    pub fn area(&self) -> usize {
        self.region.moments(self.image.0, self.image.1).0 as usize
    }

    /// Centroid of the filled region within the image (the centre of the outline where none
    /// of it is in the image), measured on each call as [`PartProjection::area`] is.
    pub fn centroid(&self) -> Point2<f64> {
        // Integer sums: exact, as sums of these f64 terms are too.
        let (area, twice_sum_x, sum_y) = self.region.moments(self.image.0, self.image.1);
        if area > 0 {
            Point2::new(twice_sum_x as f64 / 2.0 / area as f64, sum_y as f64 / area as f64)
        } else {
            Point2::from((self.cone.start().coords + self.cone.end().coords) / 2.0)
        }
    }
}

/// The image of a posed body: per-part projections and their occlusion.
///
/// ```
/// use gaitrs_body::{BodyModel, Camera, Facing, Part, Pose, Projection};
/// let camera = Camera::new(384, 288).unwrap();
/// let model = BodyModel::new(200.0, 1.0).unwrap();
/// let projection = Projection::render(&model, &Pose::standing(192.0, 150.0), &camera, Facing::Right);
/// let head = projection.part(Part::Head);
/// assert!((head.centroid().y - (150.0 - 0.405 * 200.0)).abs() < 0.5);
/// assert_eq!(projection.label(192, 69), Some(Part::Head));
/// // Standing, the near (right) arm hangs over the pelvis.
/// assert_eq!(projection.label(192, 150), Some(Part::ForearmR));
/// ```
#[derive(Debug, Clone)]
pub struct Projection {
    camera: Camera,
    facing: Facing,
    parts: [PartProjection; PART_COUNT],
    skeleton: Option<Skeleton>,
    landmarks: Landmarks,
}

impl Projection {
    /// An empty projection for `camera`'s image; [`Projection::draw`] fills it.
    pub fn new(camera: &Camera) -> Projection {
        Projection {
            camera: *camera,
            facing: Facing::Right,
            parts: Default::default(),
            skeleton: None,
            landmarks: Landmarks::default(),
        }
    }

    /// Projects `model` at `pose`, facing `facing`, through `camera`.
    pub fn render(model: &BodyModel, pose: &Pose, camera: &Camera, facing: Facing) -> Projection {
        let mut projection = Projection::new(camera);
        projection.draw(model, pose, facing);
        projection
    }

    /// Projects `model` at `pose` again, reusing this projection's buffers.
    pub fn draw(&mut self, model: &BodyModel, pose: &Pose, facing: Facing) {
        self.facing = facing;
        self.redraw(model, pose, &Part::ALL);
    }

    /// Projects only `parts` of `model` at `pose` anew, facing as last drawn: after a change
    /// of one joint angle, the part below the joint and its descendants are all that move, and
    /// only their frames and landmarks are computed again (all of them where the pelvis moved).
    pub fn redraw(&mut self, model: &BodyModel, pose: &Pose, parts: &[Part]) {
        let pelvis = self.camera.pelvis_position(pose.x, pose.y, model.hip_half_spacing());
        // Posed in place: the skeleton is not moved out of `self` and back for each redraw.
        let skeleton = match &mut self.skeleton {
            Some(skeleton) if skeleton.is_at(pelvis, self.facing) => {
                skeleton.repose(model, pose, parts);
                self.landmarks.update(model, skeleton, &self.camera, parts);
                skeleton
            }
            slot => {
                let skeleton = slot.insert(Skeleton::new(model, pose, self.facing, pelvis));
                self.landmarks = Landmarks::project(model, skeleton, &self.camera);
                skeleton
            }
        };
        for &part in parts {
            project_part(&mut self.parts[part.index()], part, model, skeleton, &self.camera);
        }
    }

    /// The camera this projection was made for.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The facing the body was drawn with.
    pub fn facing(&self) -> Facing {
        self.facing
    }

    /// One part's image.
    pub fn part(&self, part: Part) -> &PartProjection {
        &self.parts[part.index()]
    }

    /// The image points of the joints, heels and toes.
    pub fn landmarks(&self) -> &Landmarks {
        &self.landmarks
    }

    /// The parts drawn after `part`, nearer the camera.
    pub fn nearer(&self, part: Part) -> &'static [Part] {
        let order = painter_order(self.facing);
        let rank = order.iter().position(|&p| p == part).expect("every part is drawn");
        &PAINTER_ORDERS[self.facing as usize][rank + 1..]
    }

    /// True when pixel `(x, y)` of `part` is covered by a nearer part.
    pub fn is_hidden(&self, part: Part, x: i64, y: i64) -> bool {
        self.nearer(part).iter().any(|other| self.parts[other.index()].region.contains(x, y))
    }

    /// Number of `part`'s pixels not hidden by a nearer part.
    pub fn visible_area(&self, part: Part) -> usize {
        let (width, height) = (self.camera.width(), self.camera.height());
        let rows = self.parts[part.index()].region.clipped(width, height);
        rows.map(|(y, x0, x1)| (x0..=x1).filter(|&x| !self.is_hidden(part, x as i64, y as i64)).count()).sum()
    }

    /// The visible part at pixel `(x, y)`, if any.
    pub fn label(&self, x: usize, y: usize) -> Option<Part> {
        let order = painter_order(self.facing);
        order.into_iter().rev().find(|part| self.parts[part.index()].region.contains(x as i64, y as i64))
    }

    /// Writes the label image into `labels` (row-major `height × width`): [`BACKGROUND`], or
    /// `part.index() + 1` for the visible part.
    pub fn write_labels(&self, labels: &mut [u8]) {
        let (width, height) = (self.camera.width(), self.camera.height());
        labels.fill(BACKGROUND);
        for part in painter_order(self.facing) {
            let label = part.index() as u8 + 1;
            for (y, left, right) in self.parts[part.index()].region.clipped(width, height) {
                labels[y * width + left..=y * width + right].fill(label);
            }
        }
    }

    /// The label image as a new buffer (see [`Projection::write_labels`]).
    pub fn labels(&self) -> Vec<u8> {
        let mut labels = vec![BACKGROUND; self.camera.width() * self.camera.height()];
        self.write_labels(&mut labels);
        labels
    }
}

/// Projects one part's outline through `camera` and rasterizes its region into `projection`.
fn project_part(
    projection: &mut PartProjection,
    part: Part,
    model: &BodyModel,
    skeleton: &Skeleton,
    camera: &Camera,
) {
    let geometry = model.geometry(part);
    let (start, end) = (skeleton.point(part, &geometry.start), skeleton.point(part, &geometry.end));
    let cone = ProjectedCone::new(
        camera.project(&start),
        camera.project(&end),
        camera.project_radius(geometry.start_radius, start.z),
        camera.project_radius(geometry.end_radius, end.z),
    );
    projection.region.rasterize(&cone, camera.height());
    projection.image = (camera.width(), camera.height());
    projection.joint = camera.project(&skeleton.joint(part));
    projection.cone = cone;
}

/// Painter's orders, indexed by `Facing as usize`.
pub(crate) const PAINTER_ORDERS: [[Part; PART_COUNT]; 2] =
    [painter_order(Facing::Right), painter_order(Facing::Left)];

/// The order parts are drawn in, far to near, for a walker facing `facing`: the far arm, the
/// far leg, the trunk, the near leg, the near arm. Facing right, the right side is near.
pub const fn painter_order(facing: Facing) -> [Part; PART_COUNT] {
    use Part::*;
    match facing {
        Facing::Right => [
            UpperArmL, ForearmL, ThighL, ShankL, FootL, LowerTorso, UpperTorso, Neck, Head, ThighR, ShankR,
            FootR, UpperArmR, ForearmR,
        ],
        Facing::Left => [
            UpperArmR, ForearmR, ThighR, ShankR, FootR, LowerTorso, UpperTorso, Neck, Head, ThighL, ShankL,
            FootL, UpperArmL, ForearmL,
        ],
    }
}
