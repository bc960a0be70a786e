//! Projection of a posed body model into the image: per-part regions, outlines, centroids and
//! axes, and a whole-body label image with occlusion.
//!
//! Parts are drawn far to near (painter's order): the far arm, the far leg, the torso, neck
//! and head, the near leg, the near arm. Each part lies in a plane of constant depth, so this
//! order is exact for every pose.

use nalgebra::{Point2, Vector2};

use crate::camera::Camera;
use crate::cone::ProjectedCone;
use crate::kinematics::Skeleton;
use crate::landmarks::Landmarks;
use crate::model::BodyModel;
use crate::part::{PART_COUNT, Part};
use crate::pose::{Facing, Pose};
use crate::raster::Spans;

/// Label of background pixels in a label image; part `p` is labelled `p.index() + 1`.
pub const BACKGROUND: u8 = 0;

/// The drawn rectangle of a projection with no labels.
const NOTHING_DRAWN: (usize, usize, usize, usize) = (usize::MAX, 0, usize::MAX, 0);

/// A pixel on a part's visible outline and the outward normal of the outline there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryPixel {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// A vector along the outward normal of the part's outline nearest the pixel centre,
    /// image axes, not of unit length (see [`ProjectedCone::outward`]).
    pub outward: Vector2<f64>,
}

impl BoundaryPixel {
    /// The outward unit normal.
    pub fn normal(&self) -> Vector2<f64> {
        self.outward.normalize()
    }
}

/// One part's image.
#[derive(Debug, Clone, Default)]
pub struct PartProjection {
    cone: Option<ProjectedCone>,
    joint: Point2<f64>,
    region: Spans,
    area: usize,
    centroid: Point2<f64>,
    boundary: Vec<BoundaryPixel>,
}

impl PartProjection {
    /// The part's outline: the convex hull of its two end discs.
    pub fn cone(&self) -> &ProjectedCone {
        self.cone.as_ref().expect("a rendered projection has every part")
    }

    /// The part's filled region: every pixel of the image inside its outline, occluded or not.
    pub fn region(&self) -> &Spans {
        &self.region
    }

    /// The image of the part's proximal joint, the pivot of its joint angle.
    pub fn joint(&self) -> Point2<f64> {
        self.joint
    }

    /// Unit vector along the part's image axis, proximal to distal.
    pub fn axis(&self) -> Vector2<f64> {
        self.cone().axis()
    }

    /// The projected length `L` of the part's axis, pixels.
    pub fn length(&self) -> f64 {
        self.cone().length()
    }

    /// Number of image pixels in the filled region.
    pub fn area(&self) -> usize {
        self.area
    }

    /// Centroid of the filled region (the centre of the outline where none of it is in the image).
    pub fn centroid(&self) -> Point2<f64> {
        self.centroid
    }

    /// The part's visible outline pixels with their outward normals: outline pixels not
    /// hidden by a nearer part and not inside a part it is jointed to (where two parts meet
    /// at a joint, neither's outline is an edge of the body).
    pub fn boundary(&self) -> &[BoundaryPixel] {
        &self.boundary
    }
}

/// The image of a posed body: per-part projections and a label image.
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
    labels: Vec<u8>,
    /// Rows `[y0, y1)` and columns `[x0, x1)` that may hold labels.
    drawn: (usize, usize, usize, usize),
    parts: [PartProjection; PART_COUNT],
    landmarks: Landmarks,
}

impl Projection {
    /// An empty projection for `camera`'s image; [`Projection::draw`] fills it.
    pub fn new(camera: &Camera) -> Projection {
        Projection {
            camera: *camera,
            labels: vec![BACKGROUND; camera.width() * camera.height()],
            drawn: NOTHING_DRAWN,
            parts: Default::default(),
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
        let pelvis = self
            .camera
            .pelvis_position(pose.x, pose.y, model.hip_half_spacing());
        let skeleton = Skeleton::new(model, pose, facing, pelvis);
        self.landmarks = Landmarks::project(model, &skeleton, &self.camera);
        for part in Part::ALL {
            self.project_part(part, model, &skeleton);
        }
        self.clear_labels();
        for part in painter_order(facing) {
            self.fill_labels(part);
        }
        for part in Part::ALL {
            self.measure_part(part);
        }
    }

    /// Projects one part's outline and rasterizes its region.
    fn project_part(&mut self, part: Part, model: &BodyModel, skeleton: &Skeleton) {
        let geometry = model.geometry(part);
        let (start, end) = (
            skeleton.point(part, &geometry.start),
            skeleton.point(part, &geometry.end),
        );
        let cone = ProjectedCone::new(
            self.camera.project(&start),
            self.camera.project(&end),
            self.camera.project_radius(geometry.start_radius, start.z),
            self.camera.project_radius(geometry.end_radius, end.z),
        );
        let projection = &mut self.parts[part.index()];
        projection.region.rasterize(&cone, self.camera.height());
        projection.joint = self.camera.project(&skeleton.joint(part));
        projection.cone = Some(cone);
    }

    /// Resets the labels drawn by the previous pose to background.
    fn clear_labels(&mut self) {
        let (y0, y1, x0, x1) = self.drawn;
        let width = self.camera.width();
        if y0 < y1 {
            for row in self.labels[y0 * width..y1 * width].chunks_exact_mut(width) {
                row[x0..x1].fill(BACKGROUND);
            }
        }
        self.drawn = NOTHING_DRAWN;
    }

    /// Paints one part's region into the label image.
    fn fill_labels(&mut self, part: Part) {
        let (width, height) = (self.camera.width(), self.camera.height());
        let label = part.index() as u8 + 1;
        let (mut y0, mut y1, mut x0, mut x1) = self.drawn;
        for (y, left, right) in self.parts[part.index()].region.clipped(width, height) {
            self.labels[y * width + left..=y * width + right].fill(label);
            (y0, y1, x0, x1) = (y0.min(y), y1.max(y + 1), x0.min(left), x1.max(right + 1));
        }
        self.drawn = (y0, y1, x0, x1);
    }

    /// Area, centroid and visible outline of one part.
    fn measure_part(&mut self, part: Part) {
        let (width, height) = (self.camera.width(), self.camera.height());
        let label = part.index() as u8 + 1;
        let mut boundary = std::mem::take(&mut self.parts[part.index()].boundary);
        boundary.clear();
        let (parts, labels) = (&self.parts, &self.labels);
        let projection = &parts[part.index()];
        let (mut area, mut sum_x, mut sum_y) = (0usize, 0.0, 0.0);
        for (y, left, right) in projection.region.clipped(width, height) {
            let count = right - left + 1;
            area += count;
            sum_x += (left + right) as f64 * count as f64 / 2.0;
            sum_y += y as f64 * count as f64;
        }
        let cone = *projection.cone();
        let centroid = if area > 0 {
            Point2::new(sum_x / area as f64, sum_y / area as f64)
        } else {
            Point2::from((cone.start().coords + cone.end().coords) / 2.0)
        };
        let inside_jointed = |x: usize, y: usize| {
            part.jointed()
                .iter()
                .any(|other| parts[other.index()].region.contains(x as i64, y as i64))
        };
        projection.region.for_each_outline_pixel(width, height, |x, y| {
            if labels[y * width + x] == label && !inside_jointed(x, y) {
                let outward = cone.outward(&Point2::new(x as f64, y as f64));
                boundary.push(BoundaryPixel {
                    x: x as u32,
                    y: y as u32,
                    outward,
                });
            }
        });
        let projection = &mut self.parts[part.index()];
        (projection.area, projection.centroid) = (area, centroid);
        projection.boundary = boundary;
    }

    /// The camera this projection was made for.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// One part's image.
    pub fn part(&self, part: Part) -> &PartProjection {
        &self.parts[part.index()]
    }

    /// The image points of the joints, heels and toes.
    pub fn landmarks(&self) -> &Landmarks {
        &self.landmarks
    }

    /// The label image, row-major `height × width`: [`BACKGROUND`] or `part.index() + 1`.
    pub fn labels(&self) -> &[u8] {
        &self.labels
    }

    /// Number of `part`'s pixels not hidden by a nearer part.
    pub fn visible_area(&self, part: Part) -> usize {
        let (width, height) = (self.camera.width(), self.camera.height());
        let label = part.index() as u8 + 1;
        let rows = self.parts[part.index()].region.clipped(width, height);
        rows.map(|(y, x0, x1)| {
            self.labels[y * width + x0..=y * width + x1]
                .iter()
                .filter(|&&l| l == label)
                .count()
        })
        .sum()
    }

    /// The visible part at pixel `(x, y)`, if any.
    pub fn label(&self, x: usize, y: usize) -> Option<Part> {
        let label = *self.labels.get(y * self.camera.width() + x)?;
        label
            .checked_sub(1)
            .and_then(|index| Part::from_index(index as usize))
    }

    /// Writes the foreground mask (255 on the body, 0 elsewhere) into `mask`,
    /// row-major `height × width`.
    pub fn write_mask(&self, mask: &mut [u8]) {
        for (m, &label) in mask.iter_mut().zip(&self.labels) {
            *m = if label == BACKGROUND { 0 } else { 255 };
        }
    }
}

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
