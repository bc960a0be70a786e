//! Boundary matching, Eq. (2)–(4): each boundary pixel of the model's projection is tied by a
//! spring to the nearest edge pixel along its normal.

use gaitrs_body::BoundaryPixel;
use nalgebra::Vector2;

use crate::config::PefConfig;
use crate::direction::Direction;
use crate::observation::Observation;

/// A boundary pixel as the search sees it: where it is and the grid direction nearest its
/// outward normal, found once however often the pixel is matched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Probe {
    /// Column.
    pub x: i64,
    /// Row.
    pub y: i64,
    /// The grid direction nearest the outward normal.
    pub direction: Direction,
}

impl Probe {
    /// The probe of a boundary pixel of the model's projection.
    pub fn new(pixel: &BoundaryPixel) -> Probe {
        Probe { x: i64::from(pixel.x), y: i64::from(pixel.y), direction: Direction::nearest(pixel.outward) }
    }
}

/// The spring `F_i = q_i − p_i` from `probe` moved by `shift` to the nearest edge pixel `q_i`
/// on the line through it along its normal (searched both ways, outward winning a tie; an edge
/// beside a diagonal step is taken at the half step), with its length; `None` where no edge
/// lies within μ or the pixel is outside the image.
#[inline]
pub fn spring(
    observation: &Observation,
    probe: &Probe,
    shift: (i64, i64),
    mu: f64,
) -> Option<(Vector2<f64>, f64)> {
    // Pixels off the image map to offsets past it, outside the searched window.
    let at = |v: i64| usize::try_from(v).unwrap_or(usize::MAX);
    let (x, y) = (at(probe.x + shift.0), at(probe.y + shift.1));
    let out = probe.direction;
    let (half_steps, ahead) = observation.half_steps_along(x, y, out)?;
    let sign = if ahead { 1.0 } else { -1.0 };
    let steps = f64::from(half_steps) / 2.0;
    let length = steps * out.step_length();
    if length > mu {
        return None;
    }
    let (dx, dy) = out.step();
    Some((Vector2::new(dx as f64, dy as f64) * (sign * steps), length))
}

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
    /// Matches `probes`, each moved by `shift`, against the observation's edges.
    pub fn of(observation: &Observation, probes: &[Probe], shift: (i64, i64), config: &PefConfig) -> Self {
        let mut sums = BoundaryMatch::default();
        sums.add(observation, probes, shift, config);
        sums
    }

    /// Adds `probes`, each moved by `shift`, to the sums.
    pub fn add(
        &mut self,
        observation: &Observation,
        probes: &[Probe],
        shift: (i64, i64),
        config: &PefConfig,
    ) {
        // Sums in locals: stores to `self` on every probe would cost as much as the search.
        let (mut error_sum, mut force_sum, mut matched) = (self.error_sum, self.force_sum, self.matched);
        for probe in probes {
            match spring(observation, probe, shift, config.mu) {
                Some((f, length)) => {
                    error_sum += length;
                    force_sum += if length > config.rho { f * (config.rho / length) } else { f };
                    matched += 1;
                }
                None => error_sum += config.mu,
            }
        }
        (self.error_sum, self.force_sum, self.matched) = (error_sum, force_sum, matched);
        self.pixels += probes.len();
    }

    /// `E_b`, Eq. (2): the mean error in pixels; μ when there is no boundary pixel at all.
    pub fn error(&self, config: &PefConfig) -> f64 {
        if self.pixels == 0 { config.mu } else { self.error_sum / self.pixels as f64 }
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

    proptest! {
        #[test]
        fn the_fast_search_finds_what_stepping_finds(
            edges in proptest::collection::vec(proptest::bool::weighted(0.05).prop_map(u8::from), 40 * 30),
            x in -2i64..42, y in -2i64..32, angle in 0.0..std::f64::consts::TAU, mu in 1.0..15.0f64,
        ) {
            let observation = Observation::new(&vec![0; 40 * 30], &edges, 40, 30, mu).unwrap();
            let outward = Vector2::new(angle.cos(), angle.sin()) * 3.0;
            let probe = Probe { x, y, direction: Direction::nearest(outward) };
            let found = spring(&observation, &probe, (0, 0), mu);
            let expected = brute_force(&edges, 40, 30, x, y, outward, mu);
            prop_assert_eq!(found.map(|(f, _)| f), expected);
            if let Some((f, length)) = found {
                prop_assert!((f.norm() - length).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn springs_are_clipped_to_rho_and_errors_to_mu() {
        let (w, h) = (20, 1);
        let mut edges = vec![0u8; w * h];
        edges[15] = 1;
        let config = PefConfig { mu: 10.0, rho: 4.0, ..PefConfig::default() };
        let observation = Observation::new(&[0; 20], &edges, w, h, config.mu).unwrap();
        let east = Vector2::new(1.0, 0.0);
        let pixels = [
            BoundaryPixel { x: 9, y: 0, outward: east }, // edge 6 px east: clipped pull of 4
            BoundaryPixel { x: 14, y: 0, outward: east }, // 1 px east
            BoundaryPixel { x: 2, y: 0, outward: east }, // 13 px away: unmatched
        ];
        let probes: Vec<Probe> = pixels.iter().map(Probe::new).collect();
        let sums = BoundaryMatch::of(&observation, &probes, (0, 0), &config);
        assert_eq!((sums.pixels, sums.matched), (3, 2));
        assert!((sums.error(&config) - (6.0 + 1.0 + 10.0) / 3.0).abs() < 1e-12);
        assert!((sums.force() - Vector2::new((4.0 + 1.0) / 3.0, 0.0)).norm() < 1e-12);
        // Shifted two pixels right, the first pixel is 4 px from the edge, the third 11.
        let shifted = BoundaryMatch::of(&observation, &probes, (2, 0), &config);
        assert!((shifted.error(&config) - (4.0 + 1.0 + 10.0) / 3.0).abs() < 1e-12);
    }
}
