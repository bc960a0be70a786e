//! Rasterization of a projected part into horizontal spans.
//!
//! A pixel belongs to a part when its centre lies inside the part's outline. The shape is
//! convex, so each row holds one run of pixels, computed exactly from the outline: rendering
//! costs one span per row plus a fill, not a test per pixel.

use std::ops::Range;

use crate::cone::ProjectedCone;

/// The pixels of one shape, one inclusive `[x0, x1]` run per row (empty when `x0 > x1`).
///
/// Rows run from `y0` and reach one row past the image on either side, so that whether a
/// pixel on the image's first or last row lies on the shape's outline can be told; runs are
/// not clipped in `x`, for the same reason.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Spans {
    y0: i64,
    runs: Vec<(i64, i64)>,
    bounds: Option<((i64, i64), (i64, i64))>,
}

/// The empty run.
const EMPTY: (i64, i64) = (0, -1);

/// 1.5 · 2⁵²: added to an `f64` of magnitude below 2⁵¹, it leaves the nearest integer in the
/// low bits of the sum's mantissa.
const ROUNDING: f64 = 6_755_399_441_055_744.0;

/// Beyond this magnitude [`floor`] takes the slow, saturating conversion.
const FAST_RANGE: f64 = 1e9;

/// `⌊x⌋` as an integer, saturating (0 for NaN). Without SSE4.1 `f64::floor` is a call into
/// libm, and `as i64` checks its range and NaN (a fifth of rasterizing went there), so
/// [`floor_in_range`] does it within [`FAST_RANGE`].
#[inline]
fn floor(x: f64) -> i64 {
    // Also NaN: the slow conversion takes it to 0.
    if x.is_nan() || x.abs() >= FAST_RANGE {
        let truncated = x as i64;
        return truncated.saturating_sub(i64::from((truncated as f64) > x));
    }
    floor_in_range(x)
}

/// `⌊x⌋` as an integer for `|x| <` [`FAST_RANGE`]: the nearest integer is read off the
/// mantissa of `x + 1.5 · 2⁵²` and stepped down where it lies above `x`.
#[inline]
fn floor_in_range(x: f64) -> i64 {
    let shifted = x + ROUNDING;
    // `shifted − ROUNDING` is the nearest integer as an `f64`, exactly: compared with `x`
    // without waiting on a conversion from the integer.
    i64::from(shifted.to_bits() as u32 as i32) - i64::from(shifted - ROUNDING > x)
}

/// `⌈x⌉` as an integer, saturating.
#[inline]
fn ceil(x: f64) -> i64 {
    -floor(-x)
}

impl Spans {
    /// The pixels of `cone` within rows `-1 ..= height`, reusing this buffer.
    pub fn rasterize(&mut self, cone: &ProjectedCone, height: usize) {
        let (x_min, y_min, x_max, y_max) = cone.bounds();
        let first = ceil(y_min.max(-2.0)).max(-1);
        let last = floor(y_max.min(height as f64 + 1.0)).min(height as i64);
        // A row's ends lie within the cone's columns, to rounding: where those lie well inside
        // the fast range (NaN does not), no end needs the range check.
        if [x_min, x_max].iter().all(|x| x.abs() < FAST_RANGE / 2.0) {
            self.rasterize_rows(cone, first, last, floor_in_range);
        } else {
            self.rasterize_rows(cone, first, last, floor);
        }
    }

    /// Rows `first ..= last` of `cone`, each end rounded inward by `floor`.
    #[inline(always)]
    fn rasterize_rows(&mut self, cone: &ProjectedCone, first: i64, last: i64, floor: impl Fn(f64) -> i64) {
        self.y0 = first;
        self.runs.clear();
        self.runs.reserve(usize::try_from(last - first + 1).unwrap_or(0));
        // Rows, columns reached.
        let (mut top, mut bottom, mut left, mut right) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        cone.row_spans(first, last, |y, span| {
            let run = span.map_or(EMPTY, |(l, r)| (-floor(-l), floor(r)));
            if run.0 <= run.1 {
                (top, bottom) = (top.min(y), y);
                (left, right) = (left.min(run.0), right.max(run.1));
            }
            self.runs.push(run);
        });
        self.bounds = (top <= bottom).then_some(((top, bottom), (left, right)));
    }

    /// The pixels of `cone`, in a new buffer.
    pub fn of(cone: &ProjectedCone, height: usize) -> Spans {
        let mut spans = Spans::default();
        spans.rasterize(cone, height);
        spans
    }

    /// The run of row `y`, empty outside the rasterized rows.
    #[inline]
    pub fn run(&self, y: i64) -> (i64, i64) {
        usize::try_from(y - self.y0).ok().and_then(|i| self.runs.get(i)).copied().unwrap_or(EMPTY)
    }

    /// True when pixel `(x, y)` belongs to the shape.
    #[inline]
    pub fn contains(&self, x: i64, y: i64) -> bool {
        let (x0, x1) = self.run(y);
        x0 <= x && x <= x1
    }

    /// The rows and their runs clipped to an image of `width × height`, empty runs skipped.
    pub fn clipped(&self, width: usize, height: usize) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let last_column = width as i64 - 1;
        let rows = self.image_rows(height);
        self.runs[rows.clone()].iter().zip(rows).filter_map(move |(&(x0, x1), i)| {
            let (x0, x1) = (x0.max(0), x1.min(last_column));
            (x0 <= x1).then_some((self.row_at(i) as usize, x0 as usize, x1 as usize))
        })
    }

    /// The pixels inside an image of `width × height`: their number, twice the sum of their x
    /// (to stay whole) and the sum of their y.
    pub(crate) fn moments(&self, width: usize, height: usize) -> (u64, u64, u64) {
        let (rows, last_column) = (self.image_rows(height), width as i64 - 1);
        let (mut area, mut twice_sum_x, mut sum_y) = (0u64, 0u64, 0u64);
        for (y, &(x0, x1)) in (self.row_at(rows.start)..).zip(&self.runs[rows]) {
            let (x0, x1) = (x0.max(0), x1.min(last_column));
            if x0 <= x1 {
                let count = (x1 - x0 + 1) as u64;
                area += count;
                twice_sum_x += (x0 + x1) as u64 * count;
                sum_y += y as u64 * count;
            }
        }
        (area, twice_sum_x, sum_y)
    }

    /// The indices into the runs of the rows inside an image `height` rows high.
    #[inline]
    pub(crate) fn image_rows(&self, height: usize) -> Range<usize> {
        let first = usize::try_from(-self.y0).unwrap_or(0).min(self.runs.len());
        let end = usize::try_from(height as i64 - self.y0).unwrap_or(0).clamp(first, self.runs.len());
        first..end
    }

    /// Run `i`, unclipped.
    #[inline]
    pub(crate) fn run_at(&self, i: usize) -> (i64, i64) {
        self.runs[i]
    }

    /// The row of run `i`.
    #[inline]
    pub(crate) fn row_at(&self, i: usize) -> i64 {
        self.y0 + i as i64
    }

    /// The first rasterized row (see [`Spans::runs`]).
    #[inline]
    pub fn first_row(&self) -> i64 {
        self.y0
    }

    /// Every rasterized row's unclipped run (possibly empty), from [`Spans::first_row`] down.
    #[inline]
    pub fn runs(&self) -> &[(i64, i64)] {
        &self.runs
    }

    /// Every rasterized row with its unclipped run (possibly empty).
    pub fn rows(&self) -> impl Iterator<Item = (i64, (i64, i64))> + '_ {
        self.runs.iter().enumerate().map(|(i, run)| (self.y0 + i as i64, *run))
    }

    /// The outline pixels of `runs[i]` within columns `0 .. width`, as two runs, left to right,
    /// either or both possibly empty.
    #[inline(always)]
    pub(crate) fn outline_pieces(&self, i: usize, width: usize) -> [(i64, i64); 2] {
        let runs = &self.runs;
        let (x0, x1) = runs[i];
        let above = if i > 0 { runs[i - 1] } else { EMPTY };
        let below = if i + 1 < runs.len() { runs[i + 1] } else { EMPTY };
        // Interior pixels have both horizontal neighbours and both vertical ones inside.
        let inner0 = (x0 + 1).max(above.0).max(below.0);
        let inner1 = (x1 - 1).min(above.1).min(below.1);
        let pieces = if inner0 > inner1 { [(x0, x1), EMPTY] } else { [(x0, inner0 - 1), (inner1 + 1, x1)] };
        pieces.map(|(from, to)| (from.max(0), to.min(width as i64 - 1)))
    }

    /// The rows `(first, last)` and columns `(first, last)` the shape reaches, unclipped;
    /// `None` when it holds no pixel.
    pub fn bounds(&self) -> Option<((i64, i64), (i64, i64))> {
        self.bounds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn floor_and_ceil_are_those_of_f64(x in prop_oneof![-3e9..3e9f64, -40.0..40.0f64, (-80i32..80).prop_map(|k| f64::from(k) / 2.0)]) {
            prop_assert_eq!(floor(x), x.floor() as i64);
            prop_assert_eq!(ceil(x), x.ceil() as i64);
        }
    }

    #[test]
    fn floor_saturates_and_takes_nan_to_zero() {
        assert_eq!(
            (floor(f64::NAN), floor(f64::INFINITY), floor(f64::NEG_INFINITY)),
            (0, i64::MAX, i64::MIN)
        );
        assert_eq!((floor(-0.0), floor(1e9 - 0.5), floor(-1e9 + 0.5)), (0, 999_999_999, -1_000_000_000));
    }

    #[test]
    fn cones_beyond_the_fast_range_are_rasterized_exactly_too() {
        for x in [-3e12, 3e12] {
            let cone = ProjectedCone::new(Point2::new(x, 10.0), Point2::new(x + 20.0, 15.0), 4.5, 3.0);
            let spans = Spans::of(&cone, 30);
            for (y, dx) in (-1..=30i64).flat_map(|y| (-10..=30i64).map(move |dx| (y, dx))) {
                let p = Point2::new(x + dx as f64, y as f64);
                if cone.signed_distance(&p).abs() > 1e-3 {
                    assert_eq!(spans.contains(x as i64 + dx, y), cone.contains(&p), "({dx}, {y})");
                }
            }
        }
    }

    proptest! {
        #[test]
        fn spans_hold_exactly_the_pixels_whose_centres_are_inside(
            ax in -5.0..45.0f64, ay in -5.0..35.0f64, bx in -5.0..45.0f64, by in -5.0..35.0f64,
            ra in 0.3..9.0f64, rb in 0.3..9.0f64,
        ) {
            let cone = ProjectedCone::new(Point2::new(ax, ay), Point2::new(bx, by), ra, rb);
            let spans = Spans::of(&cone, 30);
            for y in -1..=30i64 {
                for x in -20..=60i64 {
                    let p = Point2::new(x as f64, y as f64);
                    if cone.signed_distance(&p).abs() > 1e-9 {
                        prop_assert_eq!(spans.contains(x, y), cone.contains(&p), "pixel ({}, {})", x, y);
                    }
                }
            }
        }

        #[test]
        fn outline_pixels_are_those_with_a_neighbour_outside(
            ax in -5.0..45.0f64, ay in -5.0..35.0f64, bx in -5.0..45.0f64, by in -5.0..35.0f64,
            ra in 0.3..9.0f64, rb in 0.3..9.0f64,
        ) {
            let (w, h) = (40usize, 30usize);
            let spans = Spans::of(&ProjectedCone::new(Point2::new(ax, ay), Point2::new(bx, by), ra, rb), h);
            let mut outline = Vec::new();
            for i in spans.image_rows(h) {
                for (x0, x1) in spans.outline_pieces(i, w) {
                    outline.extend((x0..=x1).map(|x| (x as usize, spans.row_at(i) as usize)));
                }
            }
            let mut expected = Vec::new();
            for y in 0..h as i64 {
                for x in 0..w as i64 {
                    let neighbours = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)];
                    if spans.contains(x, y) && neighbours.iter().any(|&(u, v)| !spans.contains(u, v)) {
                        expected.push((x as usize, y as usize));
                    }
                }
            }
            prop_assert_eq!(outline, expected);
        }
    }
}
