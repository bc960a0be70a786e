//! Visible outlines: the pixels of each part's outline that no nearer part hides and that do
//! not lie where it overlaps a part it is jointed to, around their common joint (there the two
//! parts are one piece of body, and neither's outline is an edge of it; elsewhere an arm's
//! outline over the torso is a true occluding edge and counts).
//!
//! Two ways to the same pixels. [`Projection::visible_outline`] tests one part's outline row by
//! row against the runs of the parts that may hide it, so it stays right after a partial
//! redraw; [`Outlines::extract`] does every part at once from a label image of the drawn pose.
//! A test holds the two equal.

use nalgebra::Point2;

use crate::cone::ProjectedCone;
use crate::hiders::{Hiders, RowHiders};
use crate::joint_zones::JointZones;
use crate::part::{PART_COUNT, Part};
use crate::projection::{BACKGROUND, BoundaryPixel, PAINTER_ORDERS, Projection};

impl Projection {
    /// Writes `part`'s visible outline into `out` (cleared first): the pixels of its region
    /// with a 4-neighbour outside it, less those hidden by a nearer part and those in the
    /// overlap with a jointed part around their joint (see [`crate::JointZones`]), each with the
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
        for i in region.image_rows(height) {
            let pieces = region.outline_pieces(i, width);
            if pieces.iter().any(|(x0, x1)| x0 <= x1) {
                let y = region.row_at(i);
                row.start(pieces);
                hiders.fill_row(self, y, &mut row);
                push_visible(image.cone(), y, &pieces, &row, out);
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

/// Appends the pixels of `pieces` of row `y` of `cone`'s outline that nothing in `row` hides
/// to `out`, each with its outward direction.
#[inline]
fn push_visible(
    cone: &ProjectedCone,
    y: i64,
    pieces: &[(i64, i64); 2],
    row: &RowHiders,
    out: &mut Vec<BoundaryPixel>,
) {
    for &(x0, x1) in pieces {
        // Pieces lie within the image's columns: `x1 + 1` does not overflow, and a half-open
        // range loops tighter than an inclusive one.
        for x in x0..x1 + 1 {
            if !row.hides(x) {
                let direction = cone.outward_direction(&Point2::new(x as f64, y as f64));
                out.push(BoundaryPixel { x: x as u32, y: y as u32, direction });
            }
        }
    }
}

/// Every part's visible outline.
#[derive(Debug, Clone)]
pub struct Outlines {
    parts: [Vec<BoundaryPixel>; PART_COUNT],
    /// Scratch: a label image of the drawn body's bounding box.
    labels: Vec<u8>,
    /// Scratch: a row's hiders.
    row: RowHiders,
}

impl Default for Outlines {
    fn default() -> Self {
        Outlines { parts: Default::default(), labels: Vec::new(), row: RowHiders::new() }
    }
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

    /// Takes the visible outlines of `parts` of `projection` anew, part by part (see
    /// [`Projection::visible_outline`]): after those parts alone were redrawn.
    pub fn update(&mut self, projection: &Projection, parts: &[Part]) {
        for &part in parts {
            projection.visible_outline(part, &mut self.parts[part.index()]);
        }
    }

    /// Extracts every part's visible outline of `projection`, the same pixels as
    /// [`Projection::visible_outline`] gives part by part, from a label image of the drawn
    /// body: a pixel is hidden where a nearer part's label covers it. Cheaper when all of them
    /// are wanted: a label read per pixel, not a search of the nearer parts' runs per row.
    pub fn extract(&mut self, projection: &Projection) {
        for outline in &mut self.parts {
            outline.clear();
        }
        let (width, height) = (projection.camera().width(), projection.camera().height());
        let Some(((top, bottom), (left, right))) = body_bounds(projection, width, height) else {
            return;
        };
        let stride = (right - left + 1) as usize;
        // Not cleared: a part's outline pixels lie in its own region, painted below, and no
        // other pixel is read.
        let size = stride * (bottom - top + 1) as usize;
        if self.labels.len() < size {
            self.labels.resize(size, BACKGROUND);
        }
        let order = &PAINTER_ORDERS[projection.facing() as usize];
        for &part in order {
            let label = part.index() as u8 + 1;
            for (y, x0, x1) in projection.part(part).region().clipped(width, height) {
                let row = (y as i64 - top) as usize * stride;
                let (a, b) = ((x0 as i64 - left) as usize, (x1 as i64 - left) as usize);
                fill(&mut self.labels[row + a..=row + b], label);
            }
        }
        let row = &mut self.row;
        for &part in order {
            // A zone of a nearer part hides only what that part's label does already.
            let zones = JointZones::of(projection, part).without(projection.nearer(part));
            let label = part.index() as u8 + 1;
            let (labels, out) = (&self.labels, &mut self.parts[part.index()]);
            let image = projection.part(part);
            let region = image.region();
            for i in region.image_rows(height) {
                let pieces = region.outline_pieces(i, width);
                if pieces.iter().any(|(x0, x1)| x0 <= x1) {
                    let y = region.row_at(i);
                    let labels = &labels[(y - top) as usize * stride..];
                    row.start(pieces);
                    row.add_zones(&zones, projection, y);
                    for (x0, x1) in pieces {
                        for x in x0..x1 + 1 {
                            if labels[(x - left) as usize] == label && !row.hides(x) {
                                let direction =
                                    image.cone().outward_direction(&Point2::new(x as f64, y as f64));
                                out.push(BoundaryPixel { x: x as u32, y: y as u32, direction });
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Sets every byte of `bytes` to `label` by whole words: a call to `memset` costs more than
/// the few words of a part's run.
#[inline]
fn fill(bytes: &mut [u8], label: u8) {
    let word = [label; 8];
    let n = bytes.len();
    // Overlapping stores: the ends are written twice over, with the same label.
    if n >= 8 {
        for start in (0..n - 8).step_by(8) {
            bytes[start..start + 8].copy_from_slice(&word);
        }
        bytes[n - 8..].copy_from_slice(&word);
    } else if n >= 4 {
        bytes[..4].copy_from_slice(&word[..4]);
        bytes[n - 4..].copy_from_slice(&word[..4]);
    } else if n > 0 {
        (bytes[0], bytes[n / 2], bytes[n - 1]) = (label, label, label);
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

#[cfg(test)]
mod tests {
    use super::fill;

    #[test]
    fn fill_sets_every_byte_and_no_other() {
        for n in 0..40 {
            let mut bytes = vec![0u8; n + 2];
            fill(&mut bytes[1..=n], 7);
            assert_eq!(bytes[0], 0);
            assert_eq!(bytes[n + 1], 0);
            assert!(bytes[1..=n].iter().all(|&b| b == 7), "{n}");
        }
    }
}
