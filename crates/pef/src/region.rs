//! Region matching, Eq. (5): how much of the model's projection lies off the foreground.
//!
//! `P1` is the model region on the foreground, `P2` the model region off it;
//! `E_r = |P2| / (|P1| + |P2|)`. The force pulls the region toward its overlap with the
//! foreground: `F_r = c1 − c2`, from the centroid of `P2` to that of `P1` (method.md §4; the
//! paper's `c1→c2` points the other way, which raises `E_r`). Only pixels inside the image
//! count: the foreground outside it is unknown.

use std::cmp::Reverse;

use gaitrs_body::{PART_COUNT, Spans};
use nalgebra::Vector2;

use crate::observation::Observation;

/// Sums over a region's pixels: how many, where, and how many on the foreground.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RegionMatch {
    /// `|P1| + |P2|`: the region's pixels inside the image.
    pub area: u64,
    /// `|P1|`: those on the foreground.
    pub inside: u64,
    /// Σx and Σy over the region.
    pub sum: Vector2<f64>,
    /// Σx and Σy over `P1`.
    pub inside_sum: Vector2<f64>,
}

impl RegionMatch {
    /// Adds the run `x0 ..= x1` of row `y` (any integers: clipped to the image here).
    pub fn add_run(&mut self, observation: &Observation, y: i64, x0: i64, x1: i64) {
        let mut sums = RunSums::default();
        sums.add_run(observation, y, x0, x1);
        self.add(&sums);
    }

    /// Matches one part's region, moved by `shift`.
    pub fn of(observation: &Observation, region: &Spans, shift: (i64, i64)) -> RegionMatch {
        let mut sums = RunSums::default();
        let (first, runs) = (region.first_row() + shift.1, region.runs());
        // The rows of each kind, by where they lie against the image and the foreground's box.
        let index = |y: i64| (y - first).clamp(0, runs.len() as i64) as usize;
        let rows = RowKinds::of(observation, index);
        let rows_of = |range: std::ops::Range<usize>| (first + range.start as i64..).zip(&runs[range]);
        let (image, foreground) = (rows.image, rows.foreground);
        for (y, &(x0, x1)) in rows_of(image.0..foreground.0).chain(rows_of(foreground.1..image.1)) {
            sums.add_off_foreground(observation, y, x0 + shift.0, x1 + shift.0);
        }
        for (y, &(x0, x1)) in rows_of(foreground.0..foreground.1) {
            sums.add_in_box(observation, y, x0 + shift.0, x1 + shift.0);
        }
        let mut region = RegionMatch::default();
        region.add(&sums);
        region
    }

    /// Matches runs `(y, x0, x1)`, sorted by row, each moved by `shift`.
    pub fn of_runs(observation: &Observation, runs: &[(i64, i64, i64)], shift: (i64, i64)) -> RegionMatch {
        let mut sums = RunSums::default();
        let index = |y: i64| runs.partition_point(|run| run.0 + shift.1 < y);
        let rows = RowKinds::of(observation, index);
        for &(y, x0, x1) in
            runs[rows.image.0..rows.foreground.0].iter().chain(&runs[rows.foreground.1..rows.image.1])
        {
            sums.add_off_foreground(observation, y + shift.1, x0 + shift.0, x1 + shift.0);
        }
        for &(y, x0, x1) in &runs[rows.foreground.0..rows.foreground.1] {
            sums.add_in_box(observation, y + shift.1, x0 + shift.0, x1 + shift.0);
        }
        let mut region = RegionMatch::default();
        region.add(&sums);
        region
    }

    /// Adds integer sums: each becomes exactly the f64 sum of its terms (all whole or half
    /// pixels, far below 2⁵³), so summing runs first changes no bit.
    fn add(&mut self, sums: &RunSums) {
        self.area += sums.area;
        self.inside += sums.inside;
        self.sum += Vector2::new(sums.twice_sum_x as f64 / 2.0, sums.sum_y as f64);
        self.inside_sum += Vector2::new(sums.inside_sum_x as f64, sums.inside_sum_y as f64);
    }

    /// `|P2|`: the region's pixels off the foreground.
    pub fn outside(&self) -> u64 {
        self.area - self.inside
    }

    /// `E_r`, Eq. (5); 1 for a region with no pixel in the image (nothing supports it).
    pub fn error(&self) -> f64 {
        if self.area == 0 { 1.0 } else { self.outside() as f64 / self.area as f64 }
    }

    /// `F_r = c1 − c2` in pixels, image axes; zero when `P1` or `P2` is empty.
    pub fn force(&self) -> Vector2<f64> {
        let outside = self.outside();
        if self.inside == 0 || outside == 0 {
            return Vector2::zeros();
        }
        let c1 = self.inside_sum / self.inside as f64;
        let c2 = (self.sum - self.inside_sum) / outside as f64;
        c1 - c2
    }
}

/// The sums of [`RegionMatch`] over runs, in integers (Σx twice over, to stay whole).
#[derive(Debug, Clone, Copy, Default)]
struct RunSums {
    area: u64,
    inside: u64,
    twice_sum_x: u64,
    sum_y: u64,
    inside_sum_x: u64,
    inside_sum_y: u64,
}

/// Which of a sequence of runs, sorted by row, lie in the image's rows (`image.0 .. image.1`)
/// and which of those in the foreground box's rows (`foreground`, within `image`), found by
/// the index of the first run at or below a row: each run is then summed without a test of
/// its row.
struct RowKinds {
    image: (usize, usize),
    foreground: (usize, usize),
}

impl RowKinds {
    #[inline(always)]
    fn of(observation: &Observation, index: impl Fn(i64) -> usize) -> RowKinds {
        let image = (index(0), index(observation.height() as i64));
        let (top, end) = observation.foreground_box_rows();
        let foreground = (index(top).clamp(image.0, image.1), index(end).clamp(image.0, image.1));
        RowKinds {
            image,
            foreground: if foreground.0 < foreground.1 { foreground } else { (image.0, image.0) },
        }
    }
}

impl RunSums {
    /// Adds the run `x0 ..= x1` of row `y` (any integers: clipped to the image here).
    #[inline(always)]
    fn add_run(&mut self, observation: &Observation, y: i64, x0: i64, x1: i64) {
        if (0..observation.height() as i64).contains(&y) {
            let (top, end) = observation.foreground_box_rows();
            if (top..end).contains(&y) {
                self.add_in_box(observation, y, x0, x1);
            } else {
                self.add_off_foreground(observation, y, x0, x1);
            }
        }
    }

    /// Adds the run `x0 ..= x1` (clipped to the image here) of row `y` of the image, which holds
    /// no foreground.
    #[inline(always)]
    fn add_off_foreground(&mut self, observation: &Observation, y: i64, x0: i64, x1: i64) {
        let (x0, x1) = (x0.max(0), x1.min(observation.width() as i64 - 1));
        if x0 <= x1 {
            let n = (x1 - x0 + 1) as u64;
            self.area += n;
            self.twice_sum_x += (x0 + x1) as u64 * n;
            self.sum_y += y as u64 * n;
        }
    }

    /// Adds the run `x0 ..= x1` (clipped to the image here) of row `y` of the foreground's box.
    #[inline(always)]
    fn add_in_box(&mut self, observation: &Observation, y: i64, x0: i64, x1: i64) {
        let (x0, x1) = (x0.max(0), x1.min(observation.width() as i64 - 1));
        if x0 <= x1 {
            let (n, on, y) = ((x1 - x0 + 1) as u64, observation.prefix_row(y).in_run(x0, x1), y as u64);
            self.area += n;
            self.inside += on.0;
            self.twice_sum_x += (x0 + x1) as u64 * n;
            self.sum_y += y * n;
            self.inside_sum_x += on.1;
            self.inside_sum_y += y * on.0;
        }
    }
}

/// The union of up to [`PART_COUNT`] regions as disjoint runs `(y, x0, x1)`, row by row, left
/// to right, into `out` (cleared first).
pub fn union_runs(regions: &[&Spans], out: &mut Vec<(i64, i64, i64)>) {
    out.clear();
    // A sweep down the rows that reads, on each, only the regions active there: those holding
    // pixels wait, `(top, bottom, index)` with the highest top last, until it reaches them.
    let mut waiting = [(0i64, 0i64, 0usize); PART_COUNT];
    let mut pending = 0;
    for (i, region) in regions.iter().enumerate() {
        if let Some(((top, bottom), _)) = region.bounds() {
            waiting[pending] = (top, bottom, i);
            pending += 1;
        }
    }
    waiting[..pending].sort_unstable_by_key(|&(top, _, _)| Reverse(top));
    // Active regions `(bottom, index, run on the row)`, kept sorted by where their runs start:
    // from one row to the next that order barely changes, so sorting them again costs little.
    let (mut active, mut live) = ([(0i64, 0usize, EMPTY); PART_COUNT], 0);
    let (mut y, mut next_end) = (0, i64::MAX);
    while pending + live > 0 {
        if live == 0 {
            y = waiting[pending - 1].0;
        }
        while pending > 0 && waiting[pending - 1].0 <= y {
            let (_, bottom, i) = waiting[pending - 1];
            (active[live], live, pending) = ((bottom, i, EMPTY), live + 1, pending - 1);
            next_end = next_end.min(bottom);
        }
        for (_, i, run) in &mut active[..live] {
            *run = regions[*i].run(y);
        }
        insertion_sort_by_start(&mut active[..live]);
        merge_row(y, active[..live].iter().map(|&(_, _, run)| run), out);
        // Regions leave at the first row past the nearest bottom.
        if y == next_end {
            let mut kept = 0;
            next_end = i64::MAX;
            for k in 0..live {
                if active[k].0 > y {
                    (active[kept], kept) = (active[k], kept + 1);
                    next_end = next_end.min(active[k].0);
                }
            }
            live = kept;
        }
        y += 1;
    }
}

/// Sorts a few entries, nearly in order already, by the start of their runs.
fn insertion_sort_by_start(entries: &mut [(i64, usize, (i64, i64))]) {
    for i in 1..entries.len() {
        let mut j = i;
        while j > 0 && entries[j - 1].2.0 > entries[j].2.0 {
            entries.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// Appends the union of one row's runs (inclusive, possibly empty; sorted by start) as
/// disjoint runs, left to right.
fn merge_row(y: i64, runs: impl Iterator<Item = (i64, i64)>, out: &mut Vec<(i64, i64, i64)>) {
    let mut current: Option<(i64, i64)> = None;
    for (x0, x1) in runs.filter(|(x0, x1)| x0 <= x1) {
        current = match current {
            Some((c0, c1)) if x0 <= c1 + 1 => Some((c0, c1.max(x1))),
            Some((c0, c1)) => {
                out.push((y, c0, c1));
                Some((x0, x1))
            }
            None => Some((x0, x1)),
        };
    }
    if let Some((c0, c1)) = current {
        out.push((y, c0, c1));
    }
}

/// The empty run.
const EMPTY: (i64, i64) = (0, -1);

#[cfg(test)]
mod tests {
    use super::*;
    use gaitrs_body::ProjectedCone;
    use nalgebra::Point2;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_union_holds_each_pixel_of_any_region_once(
            cones in proptest::collection::vec(
                (-5.0..45.0f64, -5.0..35.0f64, -5.0..45.0f64, -5.0..35.0f64, 0.3..6.0f64, 0.3..6.0f64), 0..PART_COUNT
            )
        ) {
            let regions: Vec<Spans> = cones
                .iter()
                .map(|&(ax, ay, bx, by, ra, rb)| {
                    Spans::of(&ProjectedCone::new(Point2::new(ax, ay), Point2::new(bx, by), ra, rb), 30)
                })
                .collect();
            let mut runs = Vec::new();
            union_runs(&regions.iter().collect::<Vec<_>>(), &mut runs);
            let got: Vec<(i64, i64)> = runs.iter().flat_map(|&(y, x0, x1)| (x0..=x1).map(move |x| (x, y))).collect();
            let mut expected = Vec::new();
            for y in -1..=30 {
                for x in -20..=60 {
                    if regions.iter().any(|region| region.contains(x, y)) {
                        expected.push((x, y));
                    }
                }
            }
            prop_assert_eq!(got, expected);
            // Disjoint and maximal: runs on a row neither touch nor overlap.
            prop_assert!(runs.windows(2).all(|w| w[0].0 < w[1].0 || w[0].2 + 1 < w[1].1));
        }
    }

    /// The sums of [`RegionMatch`] pixel by pixel: each pixel of `pixels` moved by `shift`,
    /// inside a `width × height` image, on the foreground or off it.
    fn reference_match(
        mask: &[u8],
        (width, height): (i64, i64),
        pixels: impl Iterator<Item = (i64, i64)>,
        shift: (i64, i64),
    ) -> RegionMatch {
        let mut sums = RegionMatch::default();
        for (x, y) in pixels.map(|(x, y)| (x + shift.0, y + shift.1)) {
            if (0..width).contains(&x) && (0..height).contains(&y) {
                let p = Vector2::new(x as f64, y as f64);
                sums.area += 1;
                sums.sum += p;
                if mask[(y * width + x) as usize] != 0 {
                    sums.inside += 1;
                    sums.inside_sum += p;
                }
            }
        }
        sums
    }

    proptest! {
        #[test]
        fn region_matches_sum_what_counting_pixels_sums(
            cones in proptest::collection::vec(
                (-15.0..55.0f64, -15.0..45.0f64, -15.0..55.0f64, -15.0..45.0f64, 0.3..9.0f64, 0.3..9.0f64), 1..4
            ),
            mask in proptest::collection::vec(proptest::bool::weighted(0.3).prop_map(u8::from), 40 * 30),
            band in (0usize..30, 0usize..30), shift in (-20i64..20, -20i64..20),
        ) {
            // The foreground within rows `band` only, so that rows above and below it hold none.
            let mask: Vec<u8> = mask.iter().enumerate().map(|(i, &m)| {
                let row = i / 40;
                m * u8::from(band.0.min(band.1) <= row && row <= band.0.max(band.1))
            }).collect();
            let observation = Observation::new(&mask, &[0; 40 * 30], 40, 30, 5.0).unwrap();
            let regions: Vec<Spans> = cones
                .iter()
                .map(|&(ax, ay, bx, by, ra, rb)| {
                    Spans::of(&ProjectedCone::new(Point2::new(ax, ay), Point2::new(bx, by), ra, rb), 30)
                })
                .collect();
            let pixels = |spans: &Spans| -> Vec<(i64, i64)> {
                spans.rows().flat_map(|(y, (x0, x1))| (x0..=x1).map(move |x| (x, y))).collect()
            };
            let one = &regions[0];
            prop_assert_eq!(
                RegionMatch::of(&observation, one, shift),
                reference_match(&mask, (40, 30), pixels(one).into_iter(), shift)
            );
            let mut runs = Vec::new();
            union_runs(&regions.iter().collect::<Vec<_>>(), &mut runs);
            let union = runs.iter().flat_map(|&(y, x0, x1)| (x0..=x1).map(move |x| (x, y)));
            prop_assert_eq!(RegionMatch::of_runs(&observation, &runs, shift), reference_match(&mask, (40, 30), union, shift));
        }
    }

    #[test]
    fn a_region_half_off_the_foreground() {
        // Foreground: the left half of a 20×10 image.
        let mask: Vec<u8> = (0..200).map(|i| u8::from(i % 20 < 10)).collect();
        let observation = Observation::new(&mask, &[0; 200], 20, 10, 5.0).unwrap();
        let mut sums = RegionMatch::default();
        for y in 2..6 {
            sums.add_run(&observation, y, 6, 13); // columns 6..=9 on, 10..=13 off
        }
        assert_eq!((sums.area, sums.inside, sums.outside()), (32, 16, 16));
        assert_eq!(sums.error(), 0.5);
        assert!((sums.force() - Vector2::new(-4.0, 0.0)).norm() < 1e-12);
        // Off the image entirely: nothing supports it.
        let mut gone = RegionMatch::default();
        gone.add_run(&observation, 20, 0, 5);
        assert_eq!((gone.area, gone.error()), (0, 1.0));
    }

    #[test]
    fn the_union_counts_overlapping_pixels_once() {
        let mask = vec![1u8; 60 * 40];
        let observation = Observation::new(&mask, &[0; 60 * 40], 60, 40, 5.0).unwrap();
        let disc =
            |x: f64| Spans::of(&ProjectedCone::new(Point2::new(x, 20.0), Point2::new(x, 20.0), 8.0, 8.0), 40);
        let (a, b) = (disc(25.0), disc(30.0));
        let mut runs = Vec::new();
        union_runs(&[&a, &b], &mut runs);
        let union = RegionMatch::of_runs(&observation, &runs, (0, 0));
        let mut expected = 0;
        for y in 0..40 {
            for x in 0..60 {
                expected += u64::from(a.contains(x, y) || b.contains(x, y));
            }
        }
        assert_eq!(union.area, expected);
        assert!(union.area < RegionMatch::of(&observation, &a, (0, 0)).area * 2);
        assert_eq!(union.error(), 0.0);
    }
}
