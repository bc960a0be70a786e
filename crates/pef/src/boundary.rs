//! Boundary matching, Eq. (2)–(4): each boundary pixel of the model's projection is tied by a
//! spring to the nearest edge pixel along its normal.

use gaitrs_body::{BoundaryPixel, Direction};
use nalgebra::Vector2;

use crate::config::PefConfig;
use crate::observation::{NONE, Observation};

/// What a boundary pixel adds to the sums when its nearest edge lies a given number of half
/// steps away along its grid direction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spring {
    /// `min(‖F_i‖, μ)`: the spring's length, μ when no edge lies within μ.
    error: f64,
    /// The clipped spring `f(F_i, ρ F_i/‖F_i‖)` in grid steps, for an edge ahead and one
    /// behind: it is `pull[0]` times the direction's step `(dx, dy)`, or `pull[1] = −pull[0]`
    /// times it; 0 when unmatched. Picking one by index, not by a branch, spares a mispredicted
    /// jump for every other pixel.
    pull: [f64; 2],
    /// Whether an edge lies within μ.
    matched: bool,
}

/// Every spring a boundary pixel can have, by whether its direction is a diagonal and by the
/// half steps to its edge (all 256 counts; 255, no edge within range, never matches): Eq.
/// (2)–(4) worked out once per configuration, so that matching a pixel takes a look-up in the
/// observation and one here.
#[derive(Debug, Clone)]
pub struct Springs {
    table: Box<[[Spring; 256]; 2]>,
}

impl Springs {
    /// The springs of `config`'s μ and ρ.
    pub fn new(config: &PefConfig) -> Springs {
        let unmatched = Spring { error: config.mu, pull: [0.0, 0.0], matched: false };
        let mut table = Box::new([[unmatched; 256]; 2]);
        for (diagonal, step_length) in [(0, 1.0), (1, std::f64::consts::SQRT_2)] {
            for half_steps in 0..NONE {
                let steps = f64::from(half_steps) / 2.0;
                let length = steps * step_length;
                if length <= config.mu {
                    let pull = if length > config.rho { steps * (config.rho / length) } else { steps };
                    let spring = Spring { error: length, pull: [pull, -pull], matched: true };
                    table[diagonal][usize::from(half_steps)] = spring;
                }
            }
        }
        Springs { table }
    }

    /// The spring of a pixel whose edge lies `half_steps` away in `direction`.
    #[inline]
    fn get(&self, direction: Direction, half_steps: u8) -> &Spring {
        // Directions alternate axis, diagonal, axis, ...
        &self.table[direction as usize % 2][usize::from(half_steps)]
    }
}

/// Each direction's pixel step `(dx, dy)` as floats, by `Direction as usize`: read, not
/// converted, per pixel.
const STEPS: [[f64; 2]; 8] = {
    let mut steps = [[0.0; 2]; 8];
    let mut i = 0;
    while i < 8 {
        let (dx, dy) = Direction::ALL[i].step();
        steps[i] = [dx as f64, dy as f64];
        i += 1;
    }
    steps
};

/// Sums over a set of boundary pixels: errors and clipped springs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BoundaryMatch {
    /// Σ min(‖F_i‖, μ), μ for unmatched pixels.
    pub error_sum: f64,
    /// Σ f(F_i, ρ F_i/‖F_i‖): each matched spring clipped to length ρ.
    pub force_sum: Vector2<f64>,
    /// Number of boundary pixels `c`.
    pub pixels: usize,
    /// How many found an edge within μ.
    pub matched: usize,
}

impl BoundaryMatch {
    /// Matches boundary pixels `pixels`, each moved by `shift`, against the observation's edges.
    pub fn of(
        observation: &Observation,
        pixels: &[BoundaryPixel],
        shift: (i64, i64),
        springs: &Springs,
    ) -> Self {
        let mut sums = BoundaryMatch::default();
        sums.add(observation, pixels, shift, springs);
        sums
    }

    /// Adds boundary pixels `pixels`, each moved by `shift`, to the sums: each pixel's spring
    /// `F_i = q_i − p_i` runs to the nearest edge pixel `q_i` on the line through it along its
    /// normal (searched both ways, outward winning a tie; an edge beside a diagonal step is
    /// taken at the half step), none where no edge lies within μ or the pixel is outside the
    /// image.
    pub fn add(
        &mut self,
        observation: &Observation,
        pixels: &[BoundaryPixel],
        shift: (i64, i64),
        springs: &Springs,
    ) {
        // Sums in locals: stores to `self` on every pixel would cost as much as the search.
        let (mut error_sum, mut fx, mut fy, mut matched) =
            (self.error_sum, self.force_sum.x, self.force_sum.y, self.matched);
        for pixel in pixels {
            let out = pixel.direction;
            let (ahead, behind) = observation.half_steps_both_ways(
                i64::from(pixel.x) + shift.0,
                i64::from(pixel.y) + shift.1,
                out,
            );
            let behind_nearer = behind < ahead;
            let spring = springs.get(out, ahead.min(behind));
            let pull = spring.pull[usize::from(behind_nearer)];
            let [dx, dy] = STEPS[out as usize];
            // Adding the unmatched springs' zero leaves the sums as they are.
            error_sum += spring.error;
            fx += dx * pull;
            fy += dy * pull;
            matched += usize::from(spring.matched);
        }
        (self.error_sum, self.force_sum, self.matched) = (error_sum, Vector2::new(fx, fy), matched);
        self.pixels += pixels.len();
    }

    /// `E_b`, Eq. (2): the mean error in pixels; μ when there is no boundary pixel at all. At
    /// most μ, also where summing many errors of μ rounds up.
    pub fn error(&self, config: &PefConfig) -> f64 {
        if self.pixels == 0 { config.mu } else { (self.error_sum / self.pixels as f64).min(config.mu) }
    }

    /// `F_b`, Eq. (4): the mean clipped spring, pixels, image axes.
    pub fn force(&self) -> Vector2<f64> {
        if self.pixels == 0 { Vector2::zeros() } else { self.force_sum / self.pixels as f64 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The spring of one pixel moved by `shift`, straight from Eq. (2)–(4): the nearer of the
    /// edges ahead and behind (ahead on a tie), `None` beyond μ; with its length.
    fn spring(
        observation: &Observation,
        pixel: &BoundaryPixel,
        shift: (i64, i64),
        mu: f64,
    ) -> Option<(Vector2<f64>, f64)> {
        let (x, y) = (i64::from(pixel.x) + shift.0, i64::from(pixel.y) + shift.1);
        let (x, y) = (usize::try_from(x).ok()?, usize::try_from(y).ok()?);
        let out = pixel.direction;
        let ahead = observation.half_steps_to_edge(x, y, out);
        let behind = observation.half_steps_to_edge(x, y, out.opposite());
        let (half_steps, sign) = match (ahead, behind) {
            (Some(a), Some(b)) if b < a => (b, -1.0),
            (Some(a), _) => (a, 1.0),
            (None, Some(b)) => (b, -1.0),
            (None, None) => return None,
        };
        let steps = f64::from(half_steps) / 2.0;
        let length = steps * out.step_length();
        if length > mu {
            return None;
        }
        let (dx, dy) = out.step();
        Some((Vector2::new(dx as f64, dy as f64) * (sign * steps), length))
    }

    /// The sums of Eq. (2) and (4) over `pixels`, one spring at a time.
    fn reference_sums(
        observation: &Observation,
        pixels: &[BoundaryPixel],
        shift: (i64, i64),
        config: &PefConfig,
    ) -> BoundaryMatch {
        let mut sums = BoundaryMatch { pixels: pixels.len(), ..BoundaryMatch::default() };
        for pixel in pixels {
            match spring(observation, pixel, shift, config.mu) {
                Some((f, length)) => {
                    sums.error_sum += length;
                    sums.force_sum += if length > config.rho { f * (config.rho / length) } else { f };
                    sums.matched += 1;
                }
                None => sums.error_sum += config.mu,
            }
        }
        sums
    }

    /// The nearest edge along the grid line, found by stepping outward and inward in turn,
    /// half a step at a time: whole steps land on the line, half steps beside a diagonal.
    fn brute_force(
        edges: &[u8],
        w: usize,
        h: usize,
        x: i64,
        y: i64,
        outward: Vector2<f64>,
        mu: f64,
    ) -> Option<Vector2<f64>> {
        if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
            return None;
        }
        let (dx, dy) = Direction::nearest(outward).step();
        let edge = |u: i64, v: i64| {
            (0..w as i64).contains(&u)
                && (0..h as i64).contains(&v)
                && edges[v as usize * w + u as usize] != 0
        };
        let inside = |u: i64, v: i64| (0..w as i64).contains(&u) && (0..h as i64).contains(&v);
        let step = ((dx * dx + dy * dy) as f64).sqrt();
        let mut half = 0i64;
        while half as f64 * step / 2.0 <= mu {
            for sign in [1, -1] {
                let (k, odd) = (half / 2, half % 2 == 1);
                let (u, v) = (x + sign * k * dx, y + sign * k * dy);
                let found = if odd {
                    dx != 0 && dy != 0 && inside(u, v) && (edge(u + sign * dx, v) || edge(u, v + sign * dy))
                } else {
                    // The walk stops at the image's edge.
                    (0..=k).all(|j| inside(x + sign * j * dx, y + sign * j * dy)) && edge(u, v)
                };
                let reachable = (0..=k).all(|j| inside(x + sign * j * dx, y + sign * j * dy));
                if found && reachable {
                    let f = half as f64 / 2.0;
                    return Some(Vector2::new((sign * dx) as f64 * f, (sign * dy) as f64 * f));
                }
            }
            half += 1;
        }
        None
    }

    fn pixel() -> impl Strategy<Value = BoundaryPixel> {
        (0u32..44, 0u32..34, 0usize..8).prop_map(|(x, y, d)| BoundaryPixel {
            x,
            y,
            direction: Direction::ALL[d],
        })
    }

    proptest! {
        #[test]
        fn the_search_finds_what_stepping_finds(
            edges in proptest::collection::vec(proptest::bool::weighted(0.05).prop_map(u8::from), 40 * 30),
            x in 0u32..42, y in 0u32..32, shift in (-2i64..=0, -2i64..=0),
            angle in 0.0..std::f64::consts::TAU, mu in 1.0..15.0f64,
        ) {
            let observation = Observation::new(&vec![0; 40 * 30], &edges, 40, 30, mu).unwrap();
            let outward = Vector2::new(angle.cos(), angle.sin()) * 3.0;
            let pixel = BoundaryPixel { x, y, direction: Direction::nearest(outward) };
            let found = spring(&observation, &pixel, shift, mu);
            let (x, y) = (i64::from(x) + shift.0, i64::from(y) + shift.1);
            let expected = brute_force(&edges, 40, 30, x, y, outward, mu);
            prop_assert_eq!(found.map(|(f, _)| f), expected);
            if let Some((f, length)) = found {
                prop_assert!((f.norm() - length).abs() < 1e-12);
            }
        }

        #[test]
        fn the_tabulated_springs_sum_to_the_springs_one_by_one_bit_for_bit(
            edges in proptest::collection::vec(proptest::bool::weighted(0.05).prop_map(u8::from), 40 * 30),
            pixels in proptest::collection::vec(pixel(), 0..60), shift in (-3i64..=3, -3i64..=3),
            range in 1.0..15.0f64, mu in 1.0..15.0f64, rho in 0.0..8.0f64,
        ) {
            let observation = Observation::new(&vec![0; 40 * 30], &edges, 40, 30, range).unwrap();
            let config = PefConfig { mu, rho, ..PefConfig::default() };
            let fast = BoundaryMatch::of(&observation, &pixels, shift, &Springs::new(&config));
            prop_assert_eq!(fast, reference_sums(&observation, &pixels, shift, &config));
        }
    }

    #[test]
    fn springs_are_clipped_to_rho_and_errors_to_mu() {
        let (w, h) = (20, 1);
        let mut edges = vec![0u8; w * h];
        edges[15] = 1;
        let config = PefConfig { mu: 10.0, rho: 4.0, ..PefConfig::default() };
        let observation = Observation::new(&[0; 20], &edges, w, h, config.mu).unwrap();
        let east = Direction::East;
        let pixels = [
            BoundaryPixel { x: 9, y: 0, direction: east }, // edge 6 px east: clipped pull of 4
            BoundaryPixel { x: 14, y: 0, direction: east }, // 1 px east
            BoundaryPixel { x: 2, y: 0, direction: east }, // 13 px away: unmatched
        ];
        let springs = Springs::new(&config);
        let sums = BoundaryMatch::of(&observation, &pixels, (0, 0), &springs);
        assert_eq!((sums.pixels, sums.matched), (3, 2));
        assert!((sums.error(&config) - (6.0 + 1.0 + 10.0) / 3.0).abs() < 1e-12);
        assert!((sums.force() - Vector2::new((4.0 + 1.0) / 3.0, 0.0)).norm() < 1e-12);
        // Shifted two pixels right, the first pixel is 4 px from the edge, the third 11.
        let shifted = BoundaryMatch::of(&observation, &pixels, (2, 0), &springs);
        assert!((shifted.error(&config) - (4.0 + 1.0 + 10.0) / 3.0).abs() < 1e-12);
    }
}
