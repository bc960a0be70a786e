//! What hides pixels of a part's outline, row by row: the runs of the nearer parts, and the
//! runs of the parts it is jointed to within the discs about their joints (see
//! [`JointZones`]).

use crate::joint_zones::JointZones;
use crate::part::{PART_COUNT, Part};
use crate::projection::Projection;
use crate::raster::Spans;

/// A run of a row, within a disc about a joint (of infinite radius for a nearer part): pixel
/// `x` is hidden when `x0 ≤ x ≤ x1` and `(x − centre)² + dy² ≤ radius²`.
#[derive(Debug, Clone, Copy)]
struct Hider {
    run: (i64, i64),
    centre: f64,
    dy_squared: f64,
    radius_squared: f64,
}

/// What hides pixels of one row of an outline, the row's outline pieces (one or two runs):
/// only the hiders whose runs reach into them are kept.
#[derive(Debug, Clone)]
pub(crate) struct RowHiders {
    hiders: [Hider; PART_COUNT + 4],
    count: usize,
    pieces: [(i64, i64); 2],
}

impl RowHiders {
    /// Room for a row's hiders, none yet.
    pub(crate) fn new() -> RowHiders {
        let none = Hider { run: (0, -1), centre: 0.0, dy_squared: 0.0, radius_squared: 0.0 };
        RowHiders { hiders: [none; PART_COUNT + 4], count: 0, pieces: [(0, -1); 2] }
    }

    /// Starts a row whose pixels to test are those of `pieces` (runs, either possibly empty).
    #[inline]
    pub(crate) fn start(&mut self, pieces: [(i64, i64); 2]) {
        (self.count, self.pieces) = (0, pieces);
    }

    #[inline]
    fn add(&mut self, hider: Hider) {
        let (x0, x1) = hider.run;
        // An empty piece may keep a hider that hides nothing: harmless.
        let [(a0, a1), (b0, b1)] = self.pieces;
        if x0 <= x1 && ((x0 <= a1 && x1 >= a0) || (x0 <= b1 && x1 >= b0)) {
            self.hiders[self.count] = hider;
            self.count += 1;
        }
    }

    /// Adds the run of a nearer part on the row.
    #[inline]
    pub(crate) fn add_nearer(&mut self, run: (i64, i64)) {
        self.add(Hider { run, centre: 0.0, dy_squared: 0.0, radius_squared: f64::INFINITY });
    }

    /// Adds `zones` where they cross row `y`.
    #[inline]
    pub(crate) fn add_zones(&mut self, zones: &JointZones, projection: &Projection, y: i64) {
        for &(other, joint, radius_squared) in &zones.zones[..zones.count] {
            let dy = y as f64 - joint.y;
            // `dx² + dy² ≥ dy²` in floating point too: no pixel of the row is in the disc.
            if dy * dy <= radius_squared {
                let run = projection.part(other).region().run(y);
                self.add(Hider { run, centre: joint.x, dy_squared: dy * dy, radius_squared });
            }
        }
    }

    /// True when pixel `x` of the row is hidden: by a nearer part, or in a joint zone (as
    /// [`JointZones::covers`] says).
    #[inline]
    pub(crate) fn hides(&self, x: i64) -> bool {
        self.hiders[..self.count].iter().any(|hider| {
            let dx = x as f64 - hider.centre;
            hider.run.0 <= x && x <= hider.run.1 && dx * dx + hider.dy_squared <= hider.radius_squared
        })
    }
}

/// What may hide pixels of one part's outline: the nearer parts whose boxes overlap its box,
/// and its joint zones.
pub(crate) struct Hiders<'a> {
    /// `(region, (first row, last row))`.
    nearer: [(&'a Spans, (i64, i64)); PART_COUNT],
    count: usize,
    zones: JointZones,
}

impl<'a> Hiders<'a> {
    /// What may hide pixels of `part`, whose region has bounds `bounds`.
    pub(crate) fn of(
        projection: &'a Projection,
        part: Part,
        ((top, bottom), (left, right)): ((i64, i64), (i64, i64)),
    ) -> Hiders<'a> {
        let mut hiders = Hiders {
            nearer: [(projection.part(part).region(), (0, -1)); PART_COUNT],
            count: 0,
            zones: JointZones::of(projection, part),
        };
        for &other in projection.nearer(part) {
            let region = projection.part(other).region();
            if let Some(((t, b), (l, r))) = region.bounds()
                && t <= bottom
                && b >= top
                && l <= right
                && r >= left
            {
                hiders.nearer[hiders.count] = (region, (t, b));
                hiders.count += 1;
            }
        }
        hiders
    }

    /// Those that reach the pieces of row `y` that `row` was started with, into `row`.
    #[inline]
    pub(crate) fn fill_row(&self, projection: &Projection, y: i64, row: &mut RowHiders) {
        for &(region, (t, b)) in &self.nearer[..self.count] {
            if t <= y && y <= b {
                row.add_nearer(region.run(y));
            }
        }
        row.add_zones(&self.zones, projection, y);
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
                    row.start([(l, r), (0, -1)]);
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
