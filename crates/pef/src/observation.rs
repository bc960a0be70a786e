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
        // Whole rows and columns OR-ed together, without an early exit, so that it vectorizes.
        let any = |pixels: &[u8]| pixels.iter().fold(0, |a, &v| a | v) != 0;
        let rows = image.chunks_exact(width);
        let Some(top) = rows.clone().position(any) else {
            return Window::default();
        };
        let bottom = rows.clone().rposition(any).unwrap_or(top);
        let mut columns = vec![0u8; width];
        for row in rows.skip(top).take(bottom - top + 1) {
            columns.iter_mut().zip(row).for_each(|(c, &v)| *c |= v);
        }
        let left = columns.iter().position(|&v| v != 0).unwrap_or(0);
        let right = columns.iter().rposition(|&v| v != 0).unwrap_or(left);
        let height = image.len() / width;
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
    /// Per direction (by `Direction as usize`), a plane of the pixels of `searched` with a
    /// one-pixel border: half steps to the nearest edge. A plane is swept a row at a time, each
    /// row from the one a step ahead, a few instructions for many pixels.
    half_steps: Vec<u8>,
    /// Pixels in one plane.
    plane: usize,
    /// The edge pixels of `searched` as 0/1 in the planes' layout, what they were swept from:
    /// kept so that [`Observation::update`] allocates nothing.
    padded: Vec<u8>,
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
        let mut observation = Observation {
            width: 0,
            height: 0,
            foreground: Window::default(),
            prefix: Vec::new(),
            searched: Window::default(),
            half_steps: Vec::new(),
            plane: 0,
            padded: Vec::new(),
            area: 0,
            sum: (0.0, 0.0),
        };
        observation.update(mask, edges, width, height, max_distance)?;
        Ok(observation)
    }

    /// Prepares the next frame in this observation's memory, as [`Observation::new`] does: a
    /// tracker's frames cost no allocation. On an error the observation is left as it was.
    pub fn update(
        &mut self,
        mask: &[u8],
        edges: &[u8],
        width: usize,
        height: usize,
        max_distance: f64,
    ) -> Result<(), PefError> {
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
        (self.width, self.height) = (width, height);
        self.foreground = Window::around(mask, width, 0);
        prefix_sums(mask, width, self.foreground, &mut self.prefix);
        self.searched = Window::around(edges, width, max_steps as usize + 1);
        padded_edges(edges, width, self.searched, &mut self.padded);
        self.plane = self.padded.len();
        self.half_steps.resize(8 * self.plane, NONE);
        for (direction, steps) in Direction::ALL.into_iter().zip(self.half_steps.chunks_exact_mut(self.plane))
        {
            half_steps_to_edge(&self.padded, self.searched, direction, max_half_steps, steps);
        }
        let (mut area, mut sum) = (0u64, (0.0, 0.0));
        let (foreground, stride) = (self.foreground, self.foreground.width + 1);
        for row in 0..foreground.height {
            let [n, sx] = self.prefix[row * stride + foreground.width];
            area += u64::from(n);
            sum = (sum.0 + f64::from(sx), sum.1 + f64::from(n) * (foreground.y0 + row) as f64);
        }
        (self.area, self.sum) = (area, sum);
        Ok(())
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

    /// Whether the foreground reaches the image's left or right edge (a walker entering or
    /// leaving, cut by the image's side).
    pub fn touches_side(&self) -> bool {
        let f = self.foreground;
        f.height > 0 && (f.x0 == 0 || f.x0 + f.width == self.width)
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
        self.prefix_row(y as i64).in_run(x0 as i64, x1 as i64)
    }

    /// The rows `first .. end` of the foreground's bounding box (empty without foreground).
    #[inline]
    pub(crate) fn foreground_box_rows(&self) -> (i64, i64) {
        let f = self.foreground;
        (f.y0 as i64, (f.y0 + f.height) as i64)
    }

    /// The prefix sums of row `y` of the foreground's bounding box, which must hold it (see
    /// [`Observation::foreground_box_rows`]).
    #[inline(always)]
    pub(crate) fn prefix_row(&self, y: i64) -> PrefixRow<'_> {
        let f = self.foreground;
        let stride = f.width + 1;
        let sums = &self.prefix[(y as usize - f.y0) * stride..][..stride];
        PrefixRow { x0: f.x0 as i64, x_end: (f.x0 + f.width) as i64, sums }
    }

    /// Half steps from pixel `(x, y)` to the nearest edge pixel in `direction` (0 when the
    /// pixel itself is an edge, odd for a pixel beside a diagonal step); `None` beyond the
    /// search range or the image.
    pub fn half_steps_to_edge(&self, x: usize, y: usize, direction: Direction) -> Option<u8> {
        let steps = self.half_steps[direction as usize * self.plane + self.searched_index(x, y)?];
        (steps != NONE).then_some(steps)
    }

    /// The half steps from pixel `(x, y)` to the nearest edge pixel in `direction` and in the
    /// opposite direction, [`NONE`] beyond the search range: both [`NONE`] outside the
    /// searched window and the image.
    #[inline]
    pub(crate) fn half_steps_both_ways(&self, x: i64, y: i64, direction: Direction) -> (u8, u8) {
        // Outside, the window's border: its first pixel is a corner, NONE in every plane.
        let i = self.searched_index(x as usize, y as usize).unwrap_or(0);
        // The opposite direction by arithmetic on the discriminant, not a look-up.
        let (ahead, behind) = (direction as usize, (direction as usize + 4) % 8);
        (self.half_steps[ahead * self.plane + i], self.half_steps[behind * self.plane + i])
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

/// One row of the foreground's prefix sums: columns `x0 .. x_end` of the bounding box.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PrefixRow<'a> {
    x0: i64,
    x_end: i64,
    /// `x_end − x0 + 1` prefix sums of the count and of x, from before column `x0`.
    sums: &'a [[u32; 2]],
}

impl PrefixRow<'_> {
    /// The number of foreground pixels in columns `x0 ..= x1` (≥ 0, within the image) of the
    /// row, and the sum of their x coordinates.
    #[inline(always)]
    pub(crate) fn in_run(&self, x0: i64, x1: i64) -> (u64, u64) {
        let (a, b) = (x0.max(self.x0), (x1 + 1).min(self.x_end));
        if a >= b {
            return (0, 0);
        }
        let ([n_a, x_a], [n_b, x_b]) = (self.sums[(a - self.x0) as usize], self.sums[(b - self.x0) as usize]);
        (u64::from(n_b - n_a), u64::from(x_b - x_a))
    }
}

/// Per row of `window`, prefix counts and prefix sums of x of the foreground, side by side.
fn prefix_sums(mask: &[u8], width: usize, window: Window, prefix: &mut Vec<[u32; 2]>) {
    let stride = window.width + 1;
    prefix.resize(window.height * stride, [0; 2]);
    for row in 0..window.height {
        prefix[row * stride] = [0; 2];
        let start = (window.y0 + row) * width + window.x0;
        let sums = &mut prefix[row * stride + 1..(row + 1) * stride];
        // Running sums in registers: reading back the element just stored would wait on it.
        let (mut n, mut x) = (0u32, 0u32);
        for ((sum, &m), column) in
            sums.iter_mut().zip(&mask[start..start + window.width]).zip(window.x0 as u32..)
        {
            let on = u32::from(m != 0);
            (n, x) = (n + on, x + on * column);
            *sum = [n, x];
        }
    }
}

/// The edge pixels of `window` as 0/1 with a border of one zero pixel all round, into `padded`.
fn padded_edges(edges: &[u8], width: usize, window: Window, padded: &mut Vec<u8>) {
    let stride = window.width + 2;
    padded.clear();
    padded.resize(stride * (window.height + 2), 0);
    for row in 0..window.height {
        let start = (window.y0 + row) * width + window.x0;
        let out = &mut padded[(row + 1) * stride + 1..(row + 1) * stride + 1 + window.width];
        for (o, &e) in out.iter_mut().zip(&edges[start..start + window.width]) {
            *o = u8::from(e != 0);
        }
    }
}

/// For every pixel of `window`, the half steps to the nearest edge pixel going in `direction`,
/// up to `max_half_steps`, else [`NONE`], into `steps`: each pixel takes the count of the pixel
/// a step ahead plus two, unless it, or for a diagonal a pixel beside the step, is an edge.
/// The map has the padded layout of `padded` (its border left [`NONE`]): a walk that leaves the
/// window never comes back to it, and no edge lies outside it within reach. A direction with a
/// vertical step is swept a row at a time, each row from the row ahead; a horizontal one by
/// passes over each row, each doubling the distance reached.
fn half_steps_to_edge(
    padded: &[u8],
    window: Window,
    direction: Direction,
    max_half_steps: u8,
    steps: &mut [u8],
) {
    let (dx, dy) = direction.step();
    let (stride, width) = (window.width + 2, window.width);
    // The border, which the buffer's last frame may have left otherwise.
    let rows = window.height + 2;
    steps[..stride].fill(NONE);
    steps[(rows - 1) * stride..rows * stride].fill(NONE);
    for row in steps[..rows * stride].chunks_exact_mut(stride) {
        (row[0], row[stride - 1]) = (NONE, NONE);
    }
    if dy == 0 {
        // Along a row by doubling: with `d` the half steps to the nearest edge up to m − 1
        // pixels ahead, `min(d[x], d[x ± m] + 2m)` is that up to 2m − 1 ahead; a few passes
        // over the row, each many pixels to an instruction, and no pixel waiting on the one
        // before it. Beyond the window no edge lies.
        let reach = usize::from(max_half_steps / 2);
        let (mut near, mut far) = (vec![0u8; width], vec![0u8; width]);
        let rows = padded.chunks_exact(stride).zip(steps.chunks_exact_mut(stride));
        for (edges, steps) in rows.skip(1).take(window.height) {
            // 0 on an edge pixel (1), NONE elsewhere (0).
            near.iter_mut().zip(&edges[1..=width]).for_each(|(d, &e)| *d = e.wrapping_sub(1));
            let mut m = 1;
            while m - 1 < reach && m < width {
                let add = u8::try_from(2 * m).unwrap_or(NONE);
                let (kept, moved) = if dx > 0 { (0..width - m, m..width) } else { (m..width, 0..width - m) };
                far.copy_from_slice(&near);
                for (d, &ahead) in far[kept].iter_mut().zip(&near[moved]) {
                    *d = (*d).min(ahead.saturating_add(add));
                }
                std::mem::swap(&mut near, &mut far);
                m *= 2;
            }
            for (out, &d) in steps[1..=width].iter_mut().zip(&near) {
                *out = if d > max_half_steps { NONE } else { d };
            }
        }
        return;
    }
    let diagonal = dx != 0;
    // Rows against dy: each after the row a step ahead of it.
    for r in 0..window.height {
        let row = if dy > 0 { window.height - r } else { r + 1 };
        let ahead_row = (row as i64 + dy) as usize;
        let (here, ahead) = (row * stride + 1, ahead_row * stride + 1);
        let shifted = |start: usize| (start as i64 + dx) as usize;
        // The row ahead, moved by dx, beside the row being written.
        let (current, from) = if dy > 0 {
            let (low, high) = steps.split_at_mut(ahead_row * stride);
            (&mut low[here..here + width], &high[(1 + dx) as usize..][..width])
        } else {
            let (low, high) = steps.split_at_mut(row * stride);
            (&mut high[1..1 + width], &low[shifted(ahead)..][..width])
        };
        let edge = &padded[here..here + width];
        let beside_x = &padded[shifted(here)..][..width];
        let beside_y = &padded[ahead..ahead + width];
        // Branch-free on 0/1 pixels, so that a row is done many pixels to an instruction.
        let walk = |next: u8| {
            let walked = next.saturating_add(2);
            if walked > max_half_steps { NONE } else { walked }
        };
        if diagonal {
            for (((out, &next), &e), (&bx, &by)) in
                current.iter_mut().zip(from).zip(edge).zip(beside_x.iter().zip(beside_y))
            {
                let beside = bx | by;
                *out = ((walk(next) & !0u8.wrapping_sub(beside)) | beside) & !0u8.wrapping_sub(e);
            }
        } else {
            for ((out, &next), &e) in current.iter_mut().zip(from).zip(edge) {
                *out = walk(next) & !0u8.wrapping_sub(e);
            }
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
        fn an_updated_observation_equals_a_new_one(
            (width, height) in (8usize..40, 6usize..30),
            before in image(40, 30, 0.05), after in image(40, 30, 0.02), max in 1u8..12
        ) {
            // A larger frame with other edges and μ first, then a smaller one, then back.
            let mut reused = Observation::new(&before, &after, 40, 30, 11.0).unwrap();
            let small = (&after[..width * height], &before[..width * height], width, height);
            for (mask, edges, width, height) in [small, (&before[..], &after[..], 40, 30)] {
                reused.update(mask, edges, width, height, f64::from(max)).unwrap();
                let fresh = Observation::new(mask, edges, width, height, f64::from(max)).unwrap();
                prop_assert_eq!(reused.foreground_area(), fresh.foreground_area());
                prop_assert_eq!(reused.foreground_centroid(), fresh.foreground_centroid());
                for y in 0..height {
                    prop_assert_eq!(reused.foreground_in_run(y, 0, width), fresh.foreground_in_run(y, 0, width));
                    for x in 0..width {
                        for direction in Direction::ALL {
                            prop_assert_eq!(
                                reused.half_steps_both_ways(x as i64, y as i64, direction),
                                fresh.half_steps_both_ways(x as i64, y as i64, direction)
                            );
                        }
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

        #[test]
        fn the_foreground_touches_a_side_when_a_side_column_holds_some(mask in image(9, 6, 0.1)) {
            let observation = Observation::new(&mask, &[0; 9 * 6], 9, 6, 10.0).unwrap();
            let side = (0..6).any(|y| mask[y * 9] != 0 || mask[y * 9 + 8] != 0);
            prop_assert_eq!(observation.touches_side(), side);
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
