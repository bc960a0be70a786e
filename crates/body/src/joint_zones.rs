//! Joint zones: where a part overlaps the parts it is jointed to, around their common joints.
//! There the two are one piece of body, and neither's outline is an edge of it.

use nalgebra::Point2;

use crate::part::Part;
use crate::projection::Projection;

/// Where a part overlaps the parts it is jointed to around their common joints: for each, the
/// disc about the joint's image of radius 1.5 r + 1 px, r the smaller of the two parts' radii
/// there (the child's proximal one, the parent's distal one), within the other part's region.
#[derive(Debug, Clone, Copy)]
pub struct JointZones {
    /// `(the other part, the joint's image, radius²)`.
    pub(crate) zones: [(Part, Point2<f64>, f64); 4],
    pub(crate) count: usize,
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

    /// Only the zones of the parts not in `parts`.
    pub(crate) fn without(mut self, parts: &[Part]) -> JointZones {
        let mut kept = 0;
        for k in 0..self.count {
            if !parts.contains(&self.zones[k].0) {
                (self.zones[kept], kept) = (self.zones[k], kept + 1);
            }
        }
        self.count = kept;
        self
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
