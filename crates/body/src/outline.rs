//! Visible outlines: the pixels of each part's outline that no nearer part hides and that do
//! not lie where it overlaps a part it is jointed to, around their common joint (there the two
//! parts are one piece of body, and neither's outline is an edge of it; elsewhere an arm's
//! outline over the torso is a true occluding edge and counts).
//!
//! A part's outline is tested row by row against the runs of the parts that may hide it (see
//! `hiders`), so it stays right after a partial redraw of other parts.

use nalgebra::Point2;

use crate::cone::ProjectedCone;
use crate::hiders::{Hiders, RowHiders};
use crate::part::{PART_COUNT, Part};
use crate::projection::{BoundaryPixel, Projection};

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

    /// Takes the visible outlines of `parts` of `projection` anew, part by part (see
    /// [`Projection::visible_outline`]): after those parts alone were redrawn.
    pub fn update(&mut self, projection: &Projection, parts: &[Part]) {
        for &part in parts {
            projection.visible_outline(part, &mut self.parts[part.index()]);
        }
    }

    /// Extracts every part's visible outline of `projection` (see
    /// [`Projection::visible_outline`]).
    pub fn extract(&mut self, projection: &Projection) {
        self.update(projection, &Part::ALL);
    }
}
