//! Visible outlines: the pixels of each part's outline that no nearer part hides and that do
//! not lie where it overlaps a part it is jointed to, around their common joint (there the two
//! parts are one piece of body, and neither's outline is an edge of it; elsewhere an arm's
//! outline over the torso is a true occluding edge and counts).
//!
//! Two ways to the same pixels. [`Projection::visible_outline`] tests one part's outline
//! against the runs of the parts that may cover it, so it stays right after a partial redraw;
//! [`Outlines::extract`] does every part at once from a label image of the drawn pose, which is
//! cheaper when all of them are wanted. A test holds the two equal.

use nalgebra::Point2;

use crate::part::{PART_COUNT, Part};
use crate::projection::{BACKGROUND, BoundaryPixel, PAINTER_ORDERS, Projection};

impl Projection {
    /// Writes `part`'s visible outline into `out` (cleared first): the pixels of its region
    /// with a 4-neighbour outside it, less those hidden by a nearer part and those in the
    /// overlap with a jointed part around their joint (see [`JointZones`]), each with the
    /// outward normal of the outline.
    pub fn visible_outline(&self, part: Part, out: &mut Vec<BoundaryPixel>) {
        out.clear();
        let (width, height) = (self.camera().width(), self.camera().height());
        let projection = self.part(part);
        let Some(((top, bottom), (left, right))) = projection.region().bounds() else {
            return;
        };
        // The nearer parts that may cover some of this one: those overlapping its box.
        let mut candidates = [(Part::Head, (0, -1)); PART_COUNT];
        let mut count = 0;
        for &other in self.nearer(part) {
            if let Some(((t, b), (l, r))) = self.part(other).region().bounds()
                && t <= bottom
                && b >= top
                && l <= right
                && r >= left
            {
                candidates[count] = (other, (t, b));
                count += 1;
            }
        }
        let candidates = &candidates[..count];
        let zones = JointZones::of(self, part);
        let cone = projection.cone();
        projection.region().for_each_outline_row(width, height, |y, runs| {
            let mut covered = [(0i64, -1i64); PART_COUNT];
            let mut n = 0;
            for &(other, (t, b)) in candidates {
                if t <= y && y <= b {
                    covered[n] = self.part(other).region().run(y);
                    n += 1;
                }
            }
            let covered = &mut covered[..n];
            covered.sort_unstable_by_key(|run| run.0);
            for &(x0, x1) in runs {
                for_each_uncovered(x0, x1, covered, |from, to| {
                    for x in from..=to {
                        if !zones.covers(self, x, y) {
                            let outward = cone.outward(&Point2::new(x as f64, y as f64));
                            out.push(BoundaryPixel { x: x as u32, y: y as u32, outward });
                        }
                    }
                });
            }
        });
    }

    /// `part`'s visible outline in a new buffer (see [`Projection::visible_outline`]).
    pub fn boundary(&self, part: Part) -> Vec<BoundaryPixel> {
        let mut out = Vec::new();
        self.visible_outline(part, &mut out);
        out
    }
}

/// Every part's visible outline, extracted at once.
#[derive(Debug, Clone, Default)]
pub struct Outlines {
    /// Label image of the drawn body's bounding box.
    labels: Vec<u8>,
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

    /// Extracts every part's visible outline of `projection`, the same pixels as
    /// [`Projection::visible_outline`] gives part by part.
    pub fn extract(&mut self, projection: &Projection) {
        for outline in &mut self.parts {
            outline.clear();
        }
        let (width, height) = (projection.camera().width(), projection.camera().height());
        let Some(((top, bottom), (left, right))) = body_bounds(projection, width, height) else {
            return;
        };
        let stride = (right - left + 1) as usize;
        self.labels.clear();
        self.labels.resize(stride * (bottom - top + 1) as usize, BACKGROUND);
        let order = &PAINTER_ORDERS[projection.facing() as usize];
        for &part in order {
            let label = part.index() as u8 + 1;
            for (y, x0, x1) in projection.part(part).region().clipped(width, height) {
                let row = (y as i64 - top) as usize * stride;
                let (a, b) = ((x0 as i64 - left) as usize, (x1 as i64 - left) as usize);
                self.labels[row + a..=row + b].fill(label);
            }
        }
        for &part in order {
            let zones = JointZones::of(projection, part);
            let label = part.index() as u8 + 1;
            let (labels, out) = (&self.labels, &mut self.parts[part.index()]);
            let image = projection.part(part);
            let region = image.region();
            for i in region.image_rows(height) {
                let pieces = region.outline_pieces(i, width);
                if pieces.iter().all(|(x0, x1)| x0 > x1) {
                    continue;
                }
                let y = region.row_at(i);
                let row = &labels[(y - top) as usize * stride..];
                for (x0, x1) in pieces {
                    for x in x0..=x1 {
                        if row[(x - left) as usize] == label && !zones.covers(projection, x, y) {
                            let outward = image.cone().outward(&Point2::new(x as f64, y as f64));
                            out.push(BoundaryPixel { x: x as u32, y: y as u32, outward });
                        }
                    }
                }
            }
        }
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
    #[inline]
    pub fn covers(&self, projection: &Projection, x: i64, y: i64) -> bool {
        self.zones[..self.count].iter().any(|(other, joint, reach_squared)| {
            let (dx, dy) = (x as f64 - joint.x, y as f64 - joint.y);
            dx * dx + dy * dy <= *reach_squared && projection.part(*other).region().contains(x, y)
        })
    }
}

/// The rows and columns the drawn body covers inside the image.
fn body_bounds(projection: &Projection, width: usize, height: usize) -> Option<((i64, i64), (i64, i64))> {
    let (w, h) = (width as i64, height as i64);
    Part::ALL
        .iter()
        .filter_map(|&part| projection.part(part).region().bounds())
        .map(|((t, b), (l, r))| ((t.max(0), b.min(h - 1)), (l.max(0), r.min(w - 1))))
        .filter(|((t, b), (l, r))| t <= b && l <= r)
        .reduce(|((t0, b0), (l0, r0)), ((t1, b1), (l1, r1))| {
            ((t0.min(t1), b0.max(b1)), (l0.min(l1), r0.max(r1)))
        })
}

/// Calls `visit(from, to)` for each maximal run of `x0 ..= x1` outside every run of `covered`
/// (inclusive runs sorted by start; empty runs have start > end).
fn for_each_uncovered(x0: i64, x1: i64, covered: &[(i64, i64)], mut visit: impl FnMut(i64, i64)) {
    let mut next = x0;
    for &(c0, c1) in covered.iter().filter(|(c0, c1)| c0 <= c1) {
        if c0 > x1 {
            break;
        }
        if c0 > next {
            visit(next, c0 - 1);
        }
        next = next.max(c1 + 1);
    }
    if next <= x1 {
        visit(next, x1);
    }
}

#[cfg(test)]
mod tests {
    use super::for_each_uncovered;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn uncovered_runs_are_the_pixels_no_run_covers(
            x0 in -5i64..30, len in 0i64..30, covered in proptest::collection::vec((-10i64..40, -3i64..12), 0..6)
        ) {
            let mut runs: Vec<(i64, i64)> = covered.into_iter().map(|(start, extent)| (start, start + extent)).collect();
            runs.sort_unstable_by_key(|run| run.0);
            let x1 = x0 + len;
            let mut got = Vec::new();
            for_each_uncovered(x0, x1, &runs, |from, to| got.extend(from..=to));
            let expected: Vec<i64> =
                (x0..=x1).filter(|x| runs.iter().all(|&(c0, c1)| *x < c0 || *x > c1)).collect();
            prop_assert_eq!(got, expected);
        }
    }
}
