//! A frame as the PEF sees it: its foreground mask and edge map, with what makes evaluating a
//! pose against them cheap, computed once per frame.
//!
//! - Per row, prefix sums of the foreground's pixel count and of its x coordinates: the
//!   foreground pixels in any run of a row, and their centroid, in O(1).
//! - For each of the eight search directions, per pixel, how far the nearest edge pixel lies
//!   that way, in half steps (0 on an edge pixel), or none within the search range: the search
//!   along a boundary pixel's normal is two look-ups.
//!
//! A diagonal search also looks at the two pixels beside each diagonal step (`(x+dx, y)` and
//! `(x, y+dy)` between `(x, y)` and `(x+dx, y+dy)`), counting such a pixel half a step away:
//! a thin, 8-connected edge has gaps a bare diagonal walk would slip through.
//!
//! Both are kept only where they can be nonzero: the sums over the foreground's bounding box,
//! the step maps over the edges' bounding box grown by the search range.

use gaitrs_body::Direction;

use crate::config::MAX_MU;
use crate::error::PefError;

/// The half-step count stored where no edge lies within the search range.
pub(crate) const NONE: u8 = u8::MAX;

/// Largest image side accepted, in pixels.
pub const MAX_SIDE: usize = 16_384;

/// A rectangle of the image: columns `x0 .. x0 + width`, rows `y0 .. y0 + height`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Window {
    x0: usize,
    y0: usize,
    width: usize,
    height: usize,
}

impl Window {
    /// The bounding box of the nonzero pixels of `image`, grown by `margin` and clipped to it.
    fn around(image: &[u8], width: usize, margin: usize) -> Window {
        let height = image.len() / width;
        let rows: Vec<usize> =
            (0..height).filter(|&y| image[y * width..(y + 1) * width].iter().any(|&v| v != 0)).collect();
        let (Some(&top), Some(&bottom)) = (rows.first(), rows.last()) else {
            return Window::default();
        };
        let columns = rows.iter().filter_map(|&y| {
            let row = &image[y * width..(y + 1) * width];
            Some((row.iter().position(|&v| v != 0)?, row.iter().rposition(|&v| v != 0)?))
        });
        let (left, right) = columns.fold((width, 0), |(l, r), (a, b)| (l.min(a), r.max(b)));
        let (x0, y0) = (left.saturating_sub(margin), top.saturating_sub(margin));
        let (x1, y1) = ((right + margin + 1).min(width), (bottom + margin + 1).min(height));
        Window { x0, y0, width: x1 - x0, height: y1 - y0 }
    }
}

/// A frame's foreground mask and edge map, prepared for evaluation.
#[derive(Debug, Clone)]
pub struct Observation {
    width: usize,
    height: usize,
    /// The foreground's bounding box.
    foreground: Window,
    /// Per row of it, `foreground.width + 1` prefix sums: of the foreground pixels' count and
    /// of their image x coordinates, side by side, so that a run's ends are two reads.
    prefix: Vec<[u32; 2]>,
    /// The edges' bounding box grown by the search range.
    searched: Window,
    /// Per pixel of `searched` with a one-pixel border, per direction (by `Direction as
    /// usize`): half steps to the nearest edge. A pixel's eight share a cache line, so the
    /// search both ways along a normal reads memory once.
    half_steps: Vec<[u8; 8]>,
    /// Foreground pixels, and the sums of their x and y.
    area: u64,
    sum: (f64, f64),
}

impl Observation {
    /// Prepares a frame: `mask` and `edges` are row-major `height × width`, nonzero meaning
    /// foreground and edge. Edges are searched for up to `max_distance` pixels away (the PEF's μ;
    /// taken to 1 … 126, a NaN is an error).
    pub fn new(
        mask: &[u8],
        edges: &[u8],
        width: usize,
        height: usize,
        max_distance: f64,
    ) -> Result<Observation, PefError> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(PefError::BadImageSize { width, height, max: MAX_SIDE });
        }
        for (name, image) in [("mask", mask), ("edges", edges)] {
            if image.len() != width * height {
                return Err(PefError::SizeMismatch { name, len: image.len(), width, height });
            }
        }
        if max_distance.is_nan() {
            return Err(PefError::BadConfig { name: "mu", value: max_distance, min: 1.0, max: MAX_MU });
        }
        let max_steps = max_distance.ceil().clamp(1.0, f64::from(NONE / 2 - 1));
        let max_half_steps = 2 * max_steps as u8;
        let foreground = Window::around(mask, width, 0);
        let prefix = prefix_sums(mask, width, foreground);
        let searched = Window::around(edges, width, max_steps as usize + 1);
        let padded = padded_edges(edges, width, searched);
        let mut half_steps = vec![[NONE; 8]; padded.len()];
        for direction in Direction::ALL {
            half_steps_to_edge(&padded, searched, direction, max_half_steps, &mut half_steps);
        }
        let (mut area, mut sum) = (0u64, (0.0, 0.0));
        let stride = foreground.width + 1;
        for row in 0..foreground.height {
            let [n, sx] = prefix[row * stride + foreground.width];
            area += u64::from(n);
            sum = (sum.0 + f64::from(sx), sum.1 + f64::from(n) * (foreground.y0 + row) as f64);
        }
        Ok(Observation { width, height, foreground, prefix, searched, half_steps, area, sum })
    }

    /// Image width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of foreground pixels.
    pub fn foreground_area(&self) -> u64 {
        self.area
    }

    /// The first and last rows holding foreground, `None` when there is none.
    pub fn foreground_rows(&self) -> Option<(usize, usize)> {
        let f = self.foreground;
        (f.height > 0).then(|| (f.y0, f.y0 + f.height - 1))
    }

    /// Centroid `(x, y)` of the foreground, `None` when there is none.
    pub fn foreground_centroid(&self) -> Option<(f64, f64)> {
        (self.area > 0).then(|| (self.sum.0 / self.area as f64, self.sum.1 / self.area as f64))
    }

    /// The number of foreground pixels in row `y`, columns `x0 ..= x1` (clipped to the
    /// image), and the sum of their x coordinates.
    #[inline(always)]
    pub fn foreground_in_run(&self, y: usize, x0: usize, x1: usize) -> (u64, u64) {
        let f = self.foreground;
        if y < f.y0 || y >= f.y0 + f.height {
            return (0, 0);
        }
        let (a, b) = (x0.max(f.x0), (x1 + 1).min(f.x0 + f.width));
        if a >= b {
            return (0, 0);
        }
        let row = (y - f.y0) * (f.width + 1);
        let (a, b) = (row + a - f.x0, row + b - f.x0);
        let ([n_a, x_a], [n_b, x_b]) = (self.prefix[a], self.prefix[b]);
        (u64::from(n_b - n_a), u64::from(x_b - x_a))
    }

    /// Half steps from pixel `(x, y)` to the nearest edge pixel in `direction` (0 when the
    /// pixel itself is an edge, odd for a pixel beside a diagonal step); `None` beyond the
    /// search range or the image.
    pub fn half_steps_to_edge(&self, x: usize, y: usize, direction: Direction) -> Option<u8> {
        let steps = self.half_steps[self.searched_index(x, y)?][direction as usize];
        (steps != NONE).then_some(steps)
    }

    /// The half steps from pixel `(x, y)` to the nearest edge pixel in each direction (by
    /// `Direction as usize`), [`NONE`] beyond the search range: all [`NONE`] outside the
    /// searched window and the image.
    #[inline]
    pub(crate) fn half_steps_at(&self, x: i64, y: i64) -> &[u8; 8] {
        // Outside, the window's border: its first pixel is a corner, all NONE.
        &self.half_steps[self.searched_index(x as usize, y as usize).unwrap_or(0)]
    }

    /// Where pixel `(x, y)` is in the step maps; `None` outside the searched window (within
    /// the image), where no edge lies within reach.
    #[inline]
    fn searched_index(&self, x: usize, y: usize) -> Option<usize> {
        let w = self.searched;
        // One comparison per axis: a pixel left of or above the window wraps round to a huge offset.
        let (u, v) = (x.wrapping_sub(w.x0), y.wrapping_sub(w.y0));
        if u < w.width && v < w.height { Some((v + 1) * (w.width + 2) + u + 1) } else { None }
    }
}

/// Per row of `window`, prefix counts and prefix sums of x of the foreground, side by side.
fn prefix_sums(mask: &[u8], width: usize, window: Window) -> Vec<[u32; 2]> {
    let stride = window.width + 1;
    let mut prefix = vec![[0u32; 2]; window.height * stride];
    for row in 0..window.height {
        let start = (window.y0 + row) * width + window.x0;
        let sums = &mut prefix[row * stride..(row + 1) * stride];
        for (i, &m) in mask[start..start + window.width].iter().enumerate() {
            let on = u32::from(m != 0);
            let [n, x] = sums[i];
            sums[i + 1] = [n + on, x + on * (window.x0 + i) as u32];
        }
    }
    prefix
}

/// The edge pixels of `window` as 0/1 with a border of one zero pixel all round.
fn padded_edges(edges: &[u8], width: usize, window: Window) -> Vec<u8> {
    let stride = window.width + 2;
    let mut padded = vec![0u8; stride * (window.height + 2)];
    for row in 0..window.height {
        let start = (window.y0 + row) * width + window.x0;
        let out = &mut padded[(row + 1) * stride + 1..(row + 1) * stride + 1 + window.width];
        for (o, &e) in out.iter_mut().zip(&edges[start..start + window.width]) {
            *o = u8::from(e != 0);
        }
    }
    padded
}

/// For every pixel of `window`, the half steps to the nearest edge pixel going in `direction`,
/// up to `max_half_steps`, else [`NONE`], into that direction's slot of `steps`: one sweep,
/// each pixel taking the count of the pixel a step ahead plus two, unless it, or for a diagonal
/// a pixel beside the step, is an edge. The map has the padded layout of `padded` (its border
/// left [`NONE`]): a walk that leaves the window never comes back to it, and no edge lies
/// outside it within reach.
fn half_steps_to_edge(
    padded: &[u8],
    window: Window,
    direction: Direction,
    max_half_steps: u8,
    steps: &mut [[u8; 8]],
) {
    let (dx, dy) = direction.step();
    let diagonal = dx != 0 && dy != 0;
    let stride = window.width + 2;
    let slot = direction as usize;
    let ahead = dy * stride as i64 + dx;
    let (beside_x, beside_y) = (dx, dy * stride as i64);
    let mut visit = |i: usize| {
        let at = |offset: i64| (i as i64 + offset) as usize;
        steps[i][slot] = if padded[i] != 0 {
            0
        } else if diagonal && (padded[at(beside_x)] != 0 || padded[at(beside_y)] != 0) {
            1
        } else {
            let next = steps[at(ahead)][slot];
            if next <= max_half_steps - 2 { next + 2 } else { NONE }
        };
    };
    // Visit each pixel after the one a step ahead of it: rows against dy, then columns against dx.
    for r in 0..window.height {
        let row = if dy > 0 { window.height - r } else { r + 1 };
        for c in 0..window.width {
            let column = if dx > 0 { window.width - c } else { c + 1 };
            visit(row * stride + column);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Walks from `(x, y)` in `direction` one pixel at a time, looking beside each diagonal
    /// step too.
    fn walk(
        edges: &[u8],
        width: usize,
        height: usize,
        x: usize,
        y: usize,
        direction: Direction,
        max: u8,
    ) -> Option<u8> {
        let (dx, dy) = direction.step();
        let edge = |u: i64, v: i64| {
            (0..width as i64).contains(&u)
                && (0..height as i64).contains(&v)
                && edges[v as usize * width + u as usize] != 0
        };
        let (x, y) = (x as i64, y as i64);
        for k in 0..=i64::from(max / 2) {
            let (u, v) = (x + dx * k, y + dy * k);
            if !(0..width as i64).contains(&u) || !(0..height as i64).contains(&v) {
                return None;
            }
            if edge(u, v) {
                return Some((2 * k) as u8);
            }
            if dx != 0 && dy != 0 && (edge(u + dx, v) || edge(u, v + dy)) && 2 * k < i64::from(max) {
                return Some((2 * k + 1) as u8);
            }
        }
        None
    }

    fn image(width: usize, height: usize, density: f64) -> impl Strategy<Value = Vec<u8>> {
        proptest::collection::vec(proptest::bool::weighted(density).prop_map(u8::from), width * height)
    }

    proptest! {
        #[test]
        fn the_step_maps_agree_with_walking_pixel_by_pixel(
            edges in prop_oneof![image(23, 17, 0.06), image(23, 17, 0.004)], max in 1u8..12
        ) {
            let observation = Observation::new(&vec![0; 23 * 17], &edges, 23, 17, f64::from(max)).unwrap();
            let max = 2 * max;
            for y in 0..17 {
                for x in 0..23 {
                    for direction in Direction::ALL {
                        prop_assert_eq!(
                            observation.half_steps_to_edge(x, y, direction),
                            walk(&edges, 23, 17, x, y, direction, max),
                            "({}, {}) {:?}", x, y, direction
                        );
                    }
                }
            }
        }

        #[test]
        fn foreground_runs_count_and_sum_their_pixels(
            mask in image(31, 5, 0.5), y in 0usize..5, x0 in 0usize..40, len in 0usize..40
        ) {
            let observation = Observation::new(&mask, &[0; 31 * 5], 31, 5, 10.0).unwrap();
            let x1 = x0 + len;
            let on: Vec<usize> = (x0..=x1.min(30)).filter(|&x| mask[y * 31 + x] != 0).collect();
            prop_assert_eq!(observation.foreground_in_run(y, x0, x1), (on.len() as u64, on.iter().sum::<usize>() as u64));
        }
    }

    #[test]
    fn the_foreground_centroid_is_its_mean_pixel() {
        let mut mask = vec![0u8; 10 * 8];
        for (x, y) in [(2, 3), (3, 3), (7, 5)] {
            mask[y * 10 + x] = 1;
        }
        let observation = Observation::new(&mask, &[0; 80], 10, 8, 5.0).unwrap();
        assert_eq!(observation.foreground_area(), 3);
        assert_eq!(observation.foreground_centroid(), Some((4.0, 11.0 / 3.0)));
        assert_eq!(observation.foreground_rows(), Some((3, 5)));
        let empty = Observation::new(&[0; 80], &[0; 80], 10, 8, 5.0).unwrap();
        assert_eq!(empty.foreground_centroid(), None);
    }

    #[test]
    fn sizes_are_checked() {
        assert!(matches!(
            Observation::new(&[0; 6], &[0; 5], 3, 2, 5.0),
            Err(PefError::SizeMismatch { name: "edges", .. })
        ));
        assert!(matches!(Observation::new(&[], &[], 0, 0, 5.0), Err(PefError::BadImageSize { .. })));
    }
}
