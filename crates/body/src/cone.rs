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
enum Shape {
    Disc { centre: Point2<f64>, radius: f64 },
    Hull { upper: Tangent, lower: Tangent },
}

/// One of the two outer tangent lines: its outward normal `m` and its contact points.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tangent {
    m: Vector2<f64>,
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
                Tangent {
                    m,
                    on_a,
                    on_b,
                    along: (on_b - on_a).normalize(),
                }
            };
            Shape::Hull {
                upper: tangent(1.0),
                lower: tangent(-1.0),
            }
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
        if length > 0.0 {
            axis / length
        } else {
            Vector2::new(0.0, 1.0)
        }
    }

    /// The tangent whose side of the axis `p` lies on.
    fn tangent_for<'a>(&self, upper: &'a Tangent, lower: &'a Tangent, p: &Point2<f64>) -> &'a Tangent {
        let n = Vector2::new(-(self.b.y - self.a.y), self.b.x - self.a.x);
        if (p - self.a).dot(&n) >= 0.0 { upper } else { lower }
    }

    /// Signed distance from `p` to the outline: negative inside, exact outside.
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        match &self.shape {
            Shape::Disc { centre, radius } => (p - centre).norm() - radius,
            Shape::Hull { upper, lower } => {
                let t = self.tangent_for(upper, lower, p);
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

    /// The outward unit normal of the outline nearest `p`: radial on the arcs, the tangent's
    /// normal along the sides.
    pub fn outward_normal(&self, p: &Point2<f64>) -> Vector2<f64> {
        let radial = |centre: &Point2<f64>, fallback: Vector2<f64>| {
            let d = p - centre;
            let norm = d.norm();
            if norm > 1e-12 { d / norm } else { fallback }
        };
        match &self.shape {
            Shape::Disc { centre, .. } => radial(centre, Vector2::new(0.0, -1.0)),
            Shape::Hull { upper, lower } => {
                let t = self.tangent_for(upper, lower, p);
                if (p - t.on_a).dot(&t.along) < 0.0 {
                    radial(&self.a, t.m)
                } else if (p - t.on_b).dot(&t.along) > 0.0 {
                    radial(&self.b, t.m)
                } else {
                    t.m
                }
            }
        }
    }

    /// The `x` interval where the horizontal line at height `y` crosses the shape.
    pub fn row_span(&self, y: f64) -> Option<(f64, f64)> {
        match &self.shape {
            Shape::Disc { centre, radius } => disc_span(centre, *radius, y),
            Shape::Hull { upper, lower } => {
                let quad = [upper.on_a, upper.on_b, lower.on_b, lower.on_a];
                [
                    disc_span(&self.a, self.ra, y),
                    disc_span(&self.b, self.rb, y),
                    polygon_span(&quad, y),
                ]
                .into_iter()
                .flatten()
                .reduce(|(l0, r0), (l1, r1)| (l0.min(l1), r0.max(r1)))
            }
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

/// Where the line at height `y` crosses a disc.
fn disc_span(centre: &Point2<f64>, radius: f64, y: f64) -> Option<(f64, f64)> {
    let dy = y - centre.y;
    let squared = radius * radius - dy * dy;
    (squared >= 0.0).then(|| {
        let half = squared.sqrt();
        (centre.x - half, centre.x + half)
    })
}

/// Where the line at height `y` crosses a convex polygon.
fn polygon_span(vertices: &[Point2<f64>], y: f64) -> Option<(f64, f64)> {
    let mut span: Option<(f64, f64)> = None;
    let mut widen = |x: f64| {
        span = Some(span.map_or((x, x), |(l, r)| (l.min(x), r.max(x))));
    };
    for (i, p) in vertices.iter().enumerate() {
        let q = vertices[(i + 1) % vertices.len()];
        let (lo, hi) = if p.y <= q.y { (p, &q) } else { (&q, p) };
        if y < lo.y || y > hi.y {
            continue;
        }
        if hi.y == lo.y {
            widen(lo.x);
            widen(hi.x);
        } else {
            widen(lo.x + (y - lo.y) * (hi.x - lo.x) / (hi.y - lo.y));
        }
    }
    span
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
