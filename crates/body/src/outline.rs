//! Visible outlines: the pixels of each part's outline that no nearer part hides and that do
//! not lie where it overlaps a part it is jointed to, around their common joint (there the two
//! parts are one piece of body, and neither's outline is an edge of it; elsewhere an arm's
//! outline over the torso is a true occluding edge and counts).
//!
//! A part's outline is tested against the runs of the nearer parts that may cover it and of
//! the parts it is jointed to, row by row, so it stays right after a partial redraw.

use nalgebra::Point2;

use crate::part::{PART_COUNT, Part};
use crate::projection::{BoundaryPixel, Projection};

impl Projection {
    /// Writes `part`'s visible outline into `out` (cleared first): the pixels of its region
    /// with a 4-neighbour outside it, less those hidden by a nearer part and those in the
    /// overlap with a jointed part around their joint (see [`JointZones`]), each with the
    /// grid direction nearest the outward normal of the outline.
    pub fn visible_outline(&self, part: Part, out: &mut Vec<BoundaryPixel>) {
        out.clear();
        let (width, height) = (self.camera().width(), self.camera().height());
        let image = self.part(part);
        let region = image.region();
        let Some(bounds) = region.bounds() else {
            return;
        };
        let hiders = Hiders::of(self, part, bounds);
        let mut row = RowHiders::new();
        let cone = image.cone();
        for i in region.image_rows(height) {
            let pieces = region.outline_pieces(i, width);
            if pieces.iter().all(|(x0, x1)| x0 > x1) {
                continue;
            }
            let y = region.row_at(i);
            hiders.fill_row(self, y, &mut row);
            for (x0, x1) in pieces {
                for x in x0..=x1 {
                    if !row.hides(x) {
                        let direction = cone.outward_direction(&Point2::new(x as f64, y as f64));
                        out.push(BoundaryPixel { x: x as u32, y: y as u32, direction });
                    }
                }
            }
        }
    }

    /// `part`'s visible outline in a new buffer (see [`Projection::visible_outline`]).
    pub fn boundary(&self, part: Part) -> Vec<BoundaryPixel> {
        let mut out = Vec::new();
        self.visible_outline(part, &mut out);
        out
    }
}

/// Every part's visible outline.
#[derive(Debug, Clone, Default)]
pub struct Outlines {
    parts: [Vec<BoundaryPixel>; PART_COUNT],
}

impl Outlines {
    /// Empty outlines; [`Outlines::extract`] fills them.
    pub fn new() -> Outlines {
        Outlines::default()
    }

    /// The visible outline of `part`, as last extracted.
    pub fn part(&self, part: Part) -> &[BoundaryPixel] {
        &self.parts[part.index()]
    }

    /// Extracts every part's visible outline of `projection` (see
    /// [`Projection::visible_outline`]).
    pub fn extract(&mut self, projection: &Projection) {
        self.update(projection, &Part::ALL);
    }

    /// Takes the visible outlines of `parts` of `projection` anew: after those parts alone
    /// were redrawn.
    pub fn update(&mut self, projection: &Projection, parts: &[Part]) {
        for &part in parts {
            projection.visible_outline(part, &mut self.parts[part.index()]);
        }
    }
}

/// What may hide pixels of a part's outline: the nearer parts whose boxes overlap its box,
/// and its joint zones.
struct Hiders {
    /// `(part, (first row, last row))`.
    nearer: [(Part, (i64, i64)); PART_COUNT],
    count: usize,
    zones: JointZones,
}

/// What hides pixels of one row of an outline.
struct RowHiders {
    hiders: [Hider; PART_COUNT + 4],
    count: usize,
}

/// A run of a row, within a disc about a joint (of infinite radius for a nearer part): pixel
/// `x` is hidden when `x0 ≤ x ≤ x1` and `(x − centre)² + dy² ≤ radius²`.
#[derive(Debug, Clone, Copy)]
struct Hider {
    run: (i64, i64),
    centre: f64,
    dy_squared: f64,
    radius_squared: f64,
}

impl Hiders {
    /// What may hide pixels of `part`, whose region has bounds `bounds`.
    fn of(
        projection: &Projection,
        part: Part,
        ((top, bottom), (left, right)): ((i64, i64), (i64, i64)),
    ) -> Hiders {
        let mut hiders = Hiders {
            nearer: [(part, (0, -1)); PART_COUNT],
            count: 0,
            zones: JointZones::of(projection, part),
        };
        for &other in projection.nearer(part) {
            if let Some(((t, b), (l, r))) = projection.part(other).region().bounds()
                && t <= bottom
                && b >= top
                && l <= right
                && r >= left
            {
                hiders.nearer[hiders.count] = (other, (t, b));
                hiders.count += 1;
            }
        }
        hiders
    }

    /// Those that reach row `y`, with their runs there, into `row`.
    #[inline]
    fn fill_row(&self, projection: &Projection, y: i64, row: &mut RowHiders) {
        row.count = 0;
        let mut add = |hider: Hider| {
            if hider.run.0 <= hider.run.1 {
                row.hiders[row.count] = hider;
                row.count += 1;
            }
        };
        for &(other, (t, b)) in &self.nearer[..self.count] {
            if t <= y && y <= b {
                let run = projection.part(other).region().run(y);
                add(Hider { run, centre: 0.0, dy_squared: 0.0, radius_squared: f64::INFINITY });
            }
        }
        let zones = &self.zones;
        for &(other, joint, radius_squared) in &zones.zones[..zones.count] {
            let dy = y as f64 - joint.y;
            // `dx² + dy² ≥ dy²` in floating point too: no pixel of the row is in the disc.
            if dy * dy <= radius_squared {
                let run = projection.part(other).region().run(y);
                add(Hider { run, centre: joint.x, dy_squared: dy * dy, radius_squared });
            }
        }
    }
}

impl RowHiders {
    /// Room for a row's hiders, none yet.
    fn new() -> RowHiders {
        let none = Hider { run: (0, -1), centre: 0.0, dy_squared: 0.0, radius_squared: 0.0 };
        RowHiders { hiders: [none; PART_COUNT + 4], count: 0 }
    }

    /// True when pixel `x` of the row is hidden: by a nearer part, or in a joint zone (as
    /// [`JointZones::covers`] says).
    #[inline]
    fn hides(&self, x: i64) -> bool {
        self.hiders[..self.count].iter().any(|hider| {
            let dx = x as f64 - hider.centre;
            hider.run.0 <= x && x <= hider.run.1 && dx * dx + hider.dy_squared <= hider.radius_squared
        })
    }
}

/// Where a part overlaps the parts it is jointed to around their common joints: for each, the
/// disc about the joint's image of radius 1.5 r + 1 px, r the smaller of the two parts' radii
/// there (the child's proximal one, the parent's distal one), within the other part's region.
#[derive(Debug, Clone, Copy)]
pub struct JointZones {
    zones: [(Part, Point2<f64>, f64); 4],
    count: usize,
}

impl JointZones {
    /// The joint zones of `part` in `projection`.
    pub fn of(projection: &Projection, part: Part) -> JointZones {
        let mut zones = [(part, Point2::origin(), 0.0); 4];
        let mut count = 0;
        for &other in part.jointed() {
            let (child, parent) = if other.parent() == Some(part) { (other, part) } else { (part, other) };
            let (child_image, parent_image) = (projection.part(child), projection.part(parent));
            let radius = child_image.cone().radii().0.min(parent_image.cone().radii().1);
            let reach = 1.5 * radius + 1.0;
            zones[count] = (other, child_image.joint(), reach * reach);
            count += 1;
        }
        JointZones { zones, count }
    }

    /// True when pixel `(x, y)` lies within the disc about the joint shared with `other`
    /// (whether or not inside `other`'s region); false when the two are not jointed.
    pub fn near(&self, other: Part, x: i64, y: i64) -> bool {
        self.zones[..self.count].iter().any(|(part, joint, reach_squared)| {
            let (dx, dy) = (x as f64 - joint.x, y as f64 - joint.y);
            *part == other && dx * dx + dy * dy <= *reach_squared
        })
    }

    /// True when pixel `(x, y)` lies in one of the zones.
    pub fn covers(&self, projection: &Projection, x: i64, y: i64) -> bool {
        self.zones[..self.count].iter().any(|(other, joint, reach_squared)| {
            let (dx, dy) = (x as f64 - joint.x, y as f64 - joint.y);
            dx * dx + dy * dy <= *reach_squared && projection.part(*other).region().contains(x, y)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BodyModel, Camera, Facing, Joint, Pose};
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn a_rows_hiders_hide_what_nearer_parts_and_joint_zones_cover(
            x in 40.0..340.0f64, angles in proptest::collection::vec(-40.0..90.0f64, 10), left in any::<bool>(),
        ) {
            let (camera, model) = (Camera::new(384, 288).unwrap(), BodyModel::new(200.0, 1.0).unwrap());
            let mut pose = Pose::standing(x, 150.0);
            for (joint, angle) in Joint::ALL.iter().zip(angles) {
                pose.set(*joint, angle);
            }
            let facing = if left { Facing::Left } else { Facing::Right };
            let projection = Projection::render(&model, &pose, &camera, facing);
            for part in Part::ALL {
                let Some(bounds) = projection.part(part).region().bounds() else { continue };
                let (hiders, zones) = (Hiders::of(&projection, part, bounds), JointZones::of(&projection, part));
                let ((top, bottom), (l, r)) = bounds;
                let mut row = RowHiders::new();
                for y in top..=bottom {
                    hiders.fill_row(&projection, y, &mut row);
                    for x in l..=r {
                        let hidden = projection.is_hidden(part, x, y) || zones.covers(&projection, x, y);
                        prop_assert_eq!(row.hides(x), hidden, "{:?} ({}, {})", part, x, y);
                    }
                }
            }
        }
    }
}
