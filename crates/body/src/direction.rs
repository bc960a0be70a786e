//! The eight pixel-grid directions an outline pixel's normal is rounded to.
//!
//! The PEF searches along a boundary pixel's normal for the nearest edge, along the nearest of
//! the eight pixel-grid directions (the four axes and the four diagonals), so that the nearest
//! edge along every direction can be tabulated once per frame. The direction differs from the
//! exact normal by at most 22.5°.

use nalgebra::Vector2;

/// A pixel-grid direction; the discriminant is its angle from +x in steps of 45°, clockwise
/// on the image (y down).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// +x.
    East,
    /// +x +y.
    SouthEast,
    /// +y.
    South,
    /// −x +y.
    SouthWest,
    /// −x.
    West,
    /// −x −y.
    NorthWest,
    /// −y.
    North,
    /// +x −y.
    NorthEast,
}

/// tan 22.5°: where a direction's octant ends.
const TAN_OCTANT: f64 = 0.414_213_562_373_095;

impl Direction {
    /// All eight, by angle.
    pub const ALL: [Direction; 8] = [
        Direction::East,
        Direction::SouthEast,
        Direction::South,
        Direction::SouthWest,
        Direction::West,
        Direction::NorthWest,
        Direction::North,
        Direction::NorthEast,
    ];

    /// The pixel step `(dx, dy)`.
    pub const fn step(self) -> (i64, i64) {
        match self {
            Direction::East => (1, 0),
            Direction::SouthEast => (1, 1),
            Direction::South => (0, 1),
            Direction::SouthWest => (-1, 1),
            Direction::West => (-1, 0),
            Direction::NorthWest => (-1, -1),
            Direction::North => (0, -1),
            Direction::NorthEast => (1, -1),
        }
    }

    /// Length of one step in pixels: 1 along an axis, √2 along a diagonal.
    pub const fn step_length(self) -> f64 {
        match self {
            Direction::East | Direction::South | Direction::West | Direction::North => 1.0,
            _ => std::f64::consts::SQRT_2,
        }
    }

    /// The opposite direction.
    pub const fn opposite(self) -> Direction {
        Direction::ALL[(self as usize + 4) % 8]
    }

    /// The direction nearest that of `v` (ties toward the lower angle); East for a zero vector.
    pub fn nearest(v: Vector2<f64>) -> Direction {
        let (ax, ay) = (v.x.abs(), v.y.abs());
        if ay <= ax * TAN_OCTANT {
            if v.x >= 0.0 { Direction::East } else { Direction::West }
        } else if ax <= ay * TAN_OCTANT {
            if v.y >= 0.0 { Direction::South } else { Direction::North }
        } else {
            match (v.x >= 0.0, v.y >= 0.0) {
                (true, true) => Direction::SouthEast,
                (false, true) => Direction::SouthWest,
                (false, false) => Direction::NorthWest,
                (true, false) => Direction::NorthEast,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_nearest_direction_is_within_an_octant(angle in 0.0..std::f64::consts::TAU, scale in 0.01..100.0f64) {
            let v = Vector2::new(angle.cos(), angle.sin()) * scale;
            let (dx, dy) = Direction::nearest(v).step();
            let d = Vector2::new(dx as f64, dy as f64).normalize();
            prop_assert!(d.dot(&v.normalize()) >= (22.5f64 + 1e-9).to_radians().cos());
        }
    }

    #[test]
    fn opposites_step_back() {
        for d in Direction::ALL {
            let ((x, y), (u, v)) = (d.step(), d.opposite().step());
            assert_eq!((x + u, y + v), (0, 0));
        }
    }
}
