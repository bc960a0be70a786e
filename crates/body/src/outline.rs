//! Visible outlines: the pixels of each part's outline that no nearer part hides and that do
//! not lie where it overlaps a part it is jointed to, around their common joint (there the two
//! parts are one piece of body, and neither's outline is an edge of it; elsewhere an arm's
//! outline over the torso is a true occluding edge and counts).
//!
//! Two ways to the same pixels. [`Projection::visible_outline`] tests one part's outline row by
//! row against the runs of the parts that may hide it, so it stays right after a partial
//! redraw; [`Outlines::extract`] does every part at once, near to far, from a bitmap of what
//! the parts taken so far cover. A test holds the two equal.

use nalgebra::Point2;

use crate::cone::ProjectedCone;
use crate::direction::Direction;
use crate::hiders::{Hiders, RowHiders};
use crate::joint_zones::JointZones;
use crate::part::{PART_COUNT, Part};
use crate::projection::{BoundaryPixel, PAINTER_ORDERS, Projection};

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
                push_visible(y, &pieces, &row, out);
            }
        }
        set_directions(image.cone(), out);
    }

    /// `part`'s visible outline in a new buffer (see [`Projection::visible_outline`]).
    pub fn boundary(&self, part: Part) -> Vec<BoundaryPixel> {
        let mut out = Vec::new();
        self.visible_outline(part, &mut out);
        out
    }
}

/// Appends the pixels of `pieces` of row `y` of an outline that nothing in `row` hides to
/// `out`, their directions left to [`set_directions`].
#[inline]
fn push_visible(y: i64, pieces: &[(i64, i64); 2], row: &RowHiders, out: &mut Vec<BoundaryPixel>) {
    for &(x0, x1) in pieces {
        // Pieces lie within the image's columns: `x1 + 1` does not overflow, and a half-open
        // range loops tighter than an inclusive one.
        for x in x0..x1 + 1 {
            if !row.hides(x) {
                out.push(BoundaryPixel { x: x as u32, y: y as u32, direction: Direction::East });
            }
        }
    }
}

/// Sets each pixel's direction to the one nearest the outward normal of `cone`'s outline
/// there: in a loop of its own over the pixels found, which keeps the cone in registers.
fn set_directions(cone: &ProjectedCone, pixels: &mut [BoundaryPixel]) {
    for pixel in pixels {
        pixel.direction = cone.outward_direction(&Point2::new(f64::from(pixel.x), f64::from(pixel.y)));
    }
}

/// Every part's visible outline.
#[derive(Debug, Clone)]
pub struct Outlines {
    parts: [Vec<BoundaryPixel>; PART_COUNT],
    /// Scratch: which pixels of the drawn body's bounding box the parts taken so far cover, a
    /// bit each, rows of whole words.
    covered: Vec<u64>,
    /// Scratch: a row's hiders.
    row: RowHiders,
}

impl Default for Outlines {
    fn default() -> Self {
        Outlines { parts: Default::default(), covered: Vec::new(), row: RowHiders::new() }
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
    /// [`Projection::visible_outline`] gives part by part, taking the parts near to far and
    /// marking what each covers in a bitmap of the drawn body: a pixel is hidden where a part
    /// taken before it covers it. Cheaper when all of them are wanted: a bit read per pixel and
    /// a few words written per row, not a search of the nearer parts' runs per row.
    pub fn extract(&mut self, projection: &Projection) {
        for outline in &mut self.parts {
            outline.clear();
        }
        let (width, height) = (projection.camera().width(), projection.camera().height());
        let Some(((top, bottom), (left, right))) = body_bounds(projection, width, height) else {
            return;
        };
        let stride = (right - left) as usize / 64 + 1;
        self.covered.clear();
        self.covered.resize(stride * (bottom - top + 1) as usize, 0);
        let row = &mut self.row;
        for &part in PAINTER_ORDERS[projection.facing() as usize].iter().rev() {
            // A zone of a nearer part hides only what that part covers already.
            let zones = JointZones::of(projection, part).without(projection.nearer(part));
            let out = &mut self.parts[part.index()];
            let image = projection.part(part);
            let region = image.region();
            for i in region.image_rows(height) {
                let y = region.row_at(i);
                let (x0, x1) = region.run_at(i);
                let (x0, x1) = (x0.max(0), x1.min(width as i64 - 1));
                if x0 > x1 {
                    continue;
                }
                let covered = &mut self.covered[(y - top) as usize * stride..][..stride];
                let pieces = region.outline_pieces(i, width);
                row.start(pieces);
                row.add_zones(&zones, projection, y);
                for (p0, p1) in pieces {
                    for x in p0..p1 + 1 {
                        let bit = (x - left) as usize;
                        if covered[bit / 64] >> (bit % 64) & 1 == 0 && !row.hides(x) {
                            out.push(BoundaryPixel { x: x as u32, y: y as u32, direction: Direction::East });
                        }
                    }
                }
                cover(covered, (x0 - left) as usize, (x1 - left) as usize);
            }
            set_directions(image.cone(), out);
        }
    }
}

/// Sets bits `a ..= b` of the bitmap `words`.
#[inline]
fn cover(words: &mut [u64], a: usize, b: usize) {
    let (first, last) = (a / 64, b / 64);
    let (from_a, to_b) = (u64::MAX << (a % 64), u64::MAX >> (63 - b % 64));
    if first == last {
        words[first] |= from_a & to_b;
    } else {
        words[first] |= from_a;
        words[first + 1..last].fill(u64::MAX);
        words[last] |= to_b;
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
    use super::cover;

    #[test]
    fn cover_sets_the_bits_asked_and_no_other() {
        for (a, b) in [(0, 0), (3, 9), (0, 63), (63, 64), (5, 130), (64, 127), (70, 191)] {
            let mut words = [0u64; 3];
            cover(&mut words, a, b);
            for bit in 0..192 {
                assert_eq!(
                    words[bit / 64] >> (bit % 64) & 1 == 1,
                    (a..=b).contains(&bit),
                    "{a}..={b}: {bit}"
                );
            }
        }
    }
}
