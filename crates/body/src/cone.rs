//! The image of one part: the convex hull of two discs.
//!
//! Every part is a truncated cone with spherical ends (the convex hull of two spheres) whose
//! axis lies in a plane parallel to the image, so its image is the convex hull of the two
//! spheres' image discs: centres `a`, `b`, radii `ra`, `rb`. Seen from outside, the outline is
//! the arc of disc `a`, a straight tangent, the arc of disc `b` and the other tangent.
//!
//! # Coordinate system
//! Image pixels, origin top-left, `x` right, `y` down (see [`crate::camera`]).

use nalgebra::{Point2, Vector2};

use crate::direction::Direction;

/// The image of one part: the convex hull of disc `(a, ra)` and disc `(b, rb)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedCone {
    a: Point2<f64>,
    b: Point2<f64>,
    ra: f64,
    rb: f64,
    shape: Shape,
}

/// The hull's outline: one disc when one contains the other, else two arcs and two tangents.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // copied by value with its cone; boxing would allocate per pose
enum Shape {
    Disc { centre: Point2<f64>, radius: f64 },
    Hull { normal: Vector2<f64>, upper: Tangent, lower: Tangent, edges: [Edge; 4] },
}

/// An edge of the quadrilateral between the four tangent points, for crossing it with rows:
/// it spans heights `y0 ≤ y ≤ y1` and lies at `x = x0 + (y − y0) slope`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    y0: f64,
    y1: f64,
    x0: f64,
    slope: f64,
}

impl Edge {
    /// The edge from `p` to `q`; a horizontal edge spans no height (its ends belong to the
    /// neighbouring edges).
    fn new(p: Point2<f64>, q: Point2<f64>) -> Edge {
        let (lo, hi) = if p.y <= q.y { (p, q) } else { (q, p) };
        if hi.y > lo.y {
            Edge { y0: lo.y, y1: hi.y, x0: lo.x, slope: (hi.x - lo.x) / (hi.y - lo.y) }
        } else {
            Edge { y0: f64::INFINITY, y1: f64::NEG_INFINITY, x0: 0.0, slope: 0.0 }
        }
    }
}

/// One of the two outer tangent lines: its outward normal `m`, the grid direction nearest it,
/// and its contact points.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tangent {
    m: Vector2<f64>,
    direction: Direction,
    on_a: Point2<f64>,
    on_b: Point2<f64>,
    /// Unit direction from `on_a` to `on_b`.
    along: Vector2<f64>,
}

impl ProjectedCone {
    /// The hull of disc `(a, ra)` and disc `(b, rb)`; radii must be ≥ 0.
    pub fn new(a: Point2<f64>, b: Point2<f64>, ra: f64, rb: f64) -> ProjectedCone {
        let axis = b - a;
        let length = axis.norm();
        let shape = if length <= (ra - rb).abs() || length == 0.0 {
            let (centre, radius) = if ra >= rb { (a, ra) } else { (b, rb) };
            Shape::Disc { centre, radius }
        } else {
            let u = axis / length;
            let n = Vector2::new(-u.y, u.x);
            let sin = (ra - rb) / length;
            let cos = (1.0 - sin * sin).sqrt();
            let tangent = |side: f64| {
                let m = u * sin + n * (side * cos);
                let (on_a, on_b) = (a + m * ra, b + m * rb);
                Tangent { m, direction: Direction::nearest(m), on_a, on_b, along: (on_b - on_a).normalize() }
            };
            let (upper, lower) = (tangent(1.0), tangent(-1.0));
            let quad = [upper.on_a, upper.on_b, lower.on_b, lower.on_a];
            let edges = [0, 1, 2, 3].map(|i| Edge::new(quad[i], quad[(i + 1) % 4]));
            Shape::Hull { normal: n, upper, lower, edges }
        };
        ProjectedCone { a, b, ra, rb, shape }
    }

    /// Centre of the proximal disc.
    pub fn start(&self) -> Point2<f64> {
        self.a
    }

    /// Centre of the distal disc.
    pub fn end(&self) -> Point2<f64> {
        self.b
    }

    /// Radii of the proximal and distal discs.
    pub fn radii(&self) -> (f64, f64) {
        (self.ra, self.rb)
    }

    /// The projected length `L`: distance between the two disc centres.
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// Unit vector along the axis, proximal to distal; straight down for a single disc.
    pub fn axis(&self) -> Vector2<f64> {
        let axis = self.b - self.a;
        let length = axis.norm();
        if length > 0.0 { axis / length } else { Vector2::new(0.0, 1.0) }
    }

    /// The tangent on the side of the axis where `p` lies (`normal` is the axis's normal).
    #[inline]
    fn tangent_for<'a>(
        &self,
        normal: &Vector2<f64>,
        upper: &'a Tangent,
        lower: &'a Tangent,
        p: &Point2<f64>,
    ) -> &'a Tangent {
        if (p - self.a).dot(normal) >= 0.0 { upper } else { lower }
    }

    /// Signed distance from `p` to the outline: negative inside, exact outside.
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        match &self.shape {
            Shape::Disc { centre, radius } => (p - centre).norm() - radius,
            Shape::Hull { normal, upper, lower, .. } => {
                let t = self.tangent_for(normal, upper, lower, p);
                if (p - t.on_a).dot(&t.along) < 0.0 {
                    (p - self.a).norm() - self.ra
                } else if (p - t.on_b).dot(&t.along) > 0.0 {
                    (p - self.b).norm() - self.rb
                } else {
                    (p - self.a).dot(&t.m) - self.ra
                }
            }
        }
    }

    /// True when `p` lies inside or on the outline.
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        self.signed_distance(p) <= 0.0
    }

    /// The piece of the outline nearest `p`: an arc, or a straight side.
    #[inline]
    fn nearest_piece(&self, p: &Point2<f64>) -> Piece<'_> {
        match &self.shape {
            Shape::Disc { centre, .. } => Piece::Arc { centre: *centre, fallback: Vector2::new(0.0, -1.0) },
            Shape::Hull { normal, upper, lower, .. } => {
                let t = self.tangent_for(normal, upper, lower, p);
                if (p - t.on_a).dot(&t.along) < 0.0 {
                    Piece::Arc { centre: self.a, fallback: t.m }
                } else if (p - t.on_b).dot(&t.along) > 0.0 {
                    Piece::Arc { centre: self.b, fallback: t.m }
                } else {
                    Piece::Side(t)
                }
            }
        }
    }

    /// A vector along the outward normal of the outline nearest `p`, not of unit length: from
    /// the disc's centre to `p` on the arcs, the tangent's unit normal along the sides. Its
    /// direction is all a search along the normal needs, and it costs no square root.
    #[inline]
    pub fn outward(&self, p: &Point2<f64>) -> Vector2<f64> {
        match self.nearest_piece(p) {
            Piece::Arc { centre, fallback } => radial(&centre, p, fallback),
            Piece::Side(t) => t.m,
        }
    }

    /// The grid direction nearest the outward normal of the outline nearest `p`,
    /// `Direction::nearest(self.outward(p))`: along a straight side the normal is the same at
    /// every pixel, so its direction is found once, with the cone.
    #[inline]
    pub fn outward_direction(&self, p: &Point2<f64>) -> Direction {
        match self.nearest_piece(p) {
            Piece::Arc { centre, fallback } => Direction::nearest(radial(&centre, p, fallback)),
            Piece::Side(t) => t.direction,
        }
    }

    /// The outward unit normal of the outline nearest `p`: radial on the arcs, the tangent's
    /// normal along the sides.
    pub fn outward_normal(&self, p: &Point2<f64>) -> Vector2<f64> {
        self.outward(p).normalize()
    }

    /// The `x` interval where the horizontal line at height `y` crosses the shape.
    // Inlined into both of rasterization's row loops: left to itself, the compiler calls it
    // from them, and a draw costs 6 % more.
    #[inline(always)]
    pub fn row_span(&self, y: f64) -> Option<(f64, f64)> {
        match &self.shape {
            Shape::Disc { centre, radius } => disc_span(centre, *radius, y),
            Shape::Hull { edges, .. } => {
                // Where both tangents cross the row, they are the row's two boundary points (the
                // outline is convex; the discs lie within): no square root. Edges 0 and 2 are the
                // tangents, 1 and 3 the chords of the discs between their tangent points.
                let ([upper, _, lower, _], y_in) = (edges, |e: &Edge| e.y0 <= y && y <= e.y1);
                if y_in(upper) && y_in(lower) {
                    let (a, b) =
                        (upper.x0 + (y - upper.y0) * upper.slope, lower.x0 + (y - lower.y0) * lower.slope);
                    return Some(if a < b { (a, b) } else { (b, a) });
                }
                self.hull_span(edges, y)
            }
        }
    }

    /// [`ProjectedCone::row_span`] of a hull's row where the two tangents do not both cross
    /// it: from the discs' spans and the crossings of the edges of the quadrilateral between
    /// the tangent points.
    #[inline(always)]
    fn hull_span(&self, edges: &[Edge; 4], y: f64) -> Option<(f64, f64)> {
        let mut span = (f64::INFINITY, f64::NEG_INFINITY);
        // Comparisons, not `f64::min` and `max`, whose NaN handling costs as much again (no
        // candidate is NaN).
        let mut widen = |(l, r): (f64, f64)| {
            span = (if l < span.0 { l } else { span.0 }, if r > span.1 { r } else { span.1 })
        };
        if let Some(interval) = disc_span(&self.a, self.ra, y) {
            widen(interval);
        }
        if let Some(interval) = disc_span(&self.b, self.rb, y) {
            widen(interval);
        }
        for edge in edges {
            if edge.y0 <= y && y <= edge.y1 {
                let x = edge.x0 + (y - edge.y0) * edge.slope;
                widen((x, x));
            }
        }
        (span.0 <= span.1).then_some(span)
    }

    /// [`ProjectedCone::row_span`] of each row `y` of `first ..= last` in turn, into
    /// `f(y, span)`: the rows where both tangents cross are taken in a loop of their own,
    /// without the tests of which case a row is, and the rest row by row.
    #[inline(always)]
    pub(crate) fn row_spans(&self, first: i64, last: i64, mut f: impl FnMut(i64, Option<(f64, f64)>)) {
        let Shape::Hull { edges, .. } = &self.shape else {
            for y in first..last.max(first - 1) + 1 {
                f(y, self.row_span(y as f64));
            }
            return;
        };
        let [upper, _, lower, _] = edges;
        // Rows `from ..= to` cross both tangents; where none do, every row is taken one by one.
        let (from, to) = both_crossed(upper, lower);
        let (from, to) = (from.max(first), to.min(last));
        let (from, to) = if from <= to { (from, to) } else { (last.max(first - 1) + 1, last) };
        for y in first..from {
            f(y, self.hull_span(edges, y as f64));
        }
        for y in from..to + 1 {
            // As in `row_span`, to the bit.
            let row = y as f64;
            let (a, b) =
                (upper.x0 + (row - upper.y0) * upper.slope, lower.x0 + (row - lower.y0) * lower.slope);
            f(y, Some(if a < b { (a, b) } else { (b, a) }));
        }
        for y in to + 1..last + 1 {
            f(y, self.hull_span(edges, y as f64));
        }
    }

    /// The bounding box `(x_min, y_min, x_max, y_max)` of the shape.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        (
            (self.a.x - self.ra).min(self.b.x - self.rb),
            (self.a.y - self.ra).min(self.b.y - self.rb),
            (self.a.x + self.ra).max(self.b.x + self.rb),
            (self.a.y + self.ra).max(self.b.y + self.rb),
        )
    }
}

/// The whole rows `(from, to)` that both edges span, `y0 ≤ y ≤ y1` for each (an empty range,
/// `from > to`, where none does or an end is NaN).
fn both_crossed(p: &Edge, q: &Edge) -> (i64, i64) {
    let ends = [p.y0, p.y1, q.y0, q.y1];
    if ends.iter().any(|y| y.is_nan()) {
        return (1, 0);
    }
    // A whole row y lies at or past an end e exactly when it lies at or past ⌈e⌉ (⌊e⌋ below);
    // the casts saturate at the infinite ends of a horizontal edge.
    (p.y0.max(q.y0).ceil() as i64, p.y1.min(q.y1).floor() as i64)
}

/// A piece of a cone's outline.
enum Piece<'a> {
    /// An arc of the disc about `centre`; its normal at the centre itself is `fallback`.
    Arc { centre: Point2<f64>, fallback: Vector2<f64> },
    /// A straight side.
    Side(&'a Tangent),
}

/// The vector from `centre` to `p`, or `fallback` where `p` is (all but) the centre.
#[inline]
fn radial(centre: &Point2<f64>, p: &Point2<f64>, fallback: Vector2<f64>) -> Vector2<f64> {
    let d = p - centre;
    if d.norm_squared() > 1e-24 { d } else { fallback }
}

/// Where the line at height `y` crosses a disc.
fn disc_span(centre: &Point2<f64>, radius: f64, y: f64) -> Option<(f64, f64)> {
    let dy = y - centre.y;
    let squared = radius * radius - dy * dy;
    (squared >= 0.0).then(|| {
        let half = squared.sqrt();
        (centre.x - half, centre.x + half)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The hull of two discs is the union of the discs interpolated between them; the
    /// distance to a disc minus its radius is convex in the interpolation parameter, so a
    /// ternary search finds the nearest one.
    fn reference_contains(a: Point2<f64>, b: Point2<f64>, ra: f64, rb: f64, p: &Point2<f64>) -> f64 {
        let gap = |t: f64| (p - (a + (b - a) * t)).norm() - (ra + (rb - ra) * t);
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..200 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if gap(m1) < gap(m2) { hi = m2 } else { lo = m1 }
        }
        gap(0.0).min(gap(1.0)).min(gap((lo + hi) / 2.0))
    }

    fn point() -> impl Strategy<Value = Point2<f64>> {
        (-40.0..40.0f64, -40.0..40.0f64).prop_map(|(x, y)| Point2::new(x, y))
    }

    proptest! {
        #[test]
        fn contains_matches_the_union_of_interpolated_discs(
            a in point(), b in point(), ra in 0.5..15.0f64, rb in 0.5..15.0f64, p in point()
        ) {
            let cone = ProjectedCone::new(a, b, ra, rb);
            let reference = reference_contains(a, b, ra, rb, &p);
            prop_assume!(reference.abs() > 1e-6);
            prop_assert_eq!(cone.contains(&p), reference < 0.0);
            if reference > 0.0 {
                prop_assert!((cone.signed_distance(&p) - reference).abs() < 1e-6);
            }
        }

        #[test]
        fn row_span_is_the_set_of_contained_points(
            a in point(), b in point(), ra in 0.5..15.0f64, rb in 0.5..15.0f64,
            y in -50.0..50.0f64, x in -60.0..60.0f64
        ) {
            let cone = ProjectedCone::new(a, b, ra, rb);
            let p = Point2::new(x, y);
            prop_assume!(cone.signed_distance(&p).abs() > 1e-7);
            let in_span = cone.row_span(y).is_some_and(|(l, r)| l <= x && x <= r);
            prop_assert_eq!(in_span, cone.contains(&p));
        }

        #[test]
        fn row_spans_are_the_row_span_of_each_row(
            a in point(), b in point(), ra in 0.0..15.0f64, rb in 0.0..15.0f64,
            first in -50i64..50, rows in 0i64..100,
        ) {
            let cone = ProjectedCone::new(a, b, ra, rb);
            let mut spans = Vec::new();
            cone.row_spans(first, first + rows - 1, |y, span| spans.push((y, span)));
            let expected: Vec<_> = (first..first + rows).map(|y| (y, cone.row_span(y as f64))).collect();
            prop_assert_eq!(spans, expected);
        }

        #[test]
        fn the_outward_direction_is_that_nearest_the_outward_normal(
            a in point(), b in point(), ra in 0.0..15.0f64, rb in 0.0..15.0f64, p in point()
        ) {
            let cone = ProjectedCone::new(a, b, ra, rb);
            prop_assert_eq!(cone.outward_direction(&p), Direction::nearest(cone.outward(&p)));
            prop_assert_eq!(cone.outward_direction(&a), Direction::nearest(cone.outward(&a)));
        }

        #[test]
        fn outward_normal_points_up_the_distance(
            a in point(), b in point(), ra in 0.5..15.0f64, rb in 0.5..15.0f64, p in point()
        ) {
            let cone = ProjectedCone::new(a, b, ra, rb);
            let d = cone.signed_distance(&p);
            prop_assume!(d > 0.01);
            let n = cone.outward_normal(&p);
            prop_assert!((n.norm() - 1.0).abs() < 1e-9);
            let h = 1e-4;
            prop_assert!(cone.signed_distance(&(p + n * h)) > d + 0.99 * h);
        }
    }

    #[test]
    fn a_vertical_cone_has_the_tangent_sides_expected() {
        let cone = ProjectedCone::new(Point2::new(0.0, 0.0), Point2::new(0.0, 100.0), 10.0, 10.0);
        assert_eq!(cone.row_span(50.0), Some((-10.0, 10.0)));
        assert_eq!(cone.row_span(-10.0), Some((0.0, 0.0)));
        assert_eq!(cone.row_span(110.5), None);
        let n = cone.outward_normal(&Point2::new(10.0, 50.0));
        assert!((n - Vector2::new(1.0, 0.0)).norm() < 1e-12);
        assert_eq!(cone.length(), 100.0);
    }
}
