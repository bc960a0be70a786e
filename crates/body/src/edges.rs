//! The ideal edge map of a projection: where a picture of the model with a colour of its own
//! for each part would show an edge.

use crate::joint_zones::JointZones;
use crate::part::Part;
use crate::projection::{BACKGROUND, Projection};

impl Projection {
    /// The ideal edge map (row-major `height × width`, 1 on an edge): the body's pixels with a
    /// 4-neighbour of another part or of the background, except around the joint of two parts
    /// jointed to each other (see [`JointZones`]), where they are one piece of body. A clean
    /// observation of the model for tests and synthetic data.
    pub fn edges(&self) -> Vec<u8> {
        let (w, h) = (self.camera().width(), self.camera().height());
        let labels = self.labels();
        let part = |label: u8| label.checked_sub(1).and_then(|i| Part::from_index(i as usize));
        let zones = Part::ALL.map(|p| JointZones::of(self, p));
        let differs = |here: Part, there: u8, x: usize, y: usize| match part(there) {
            Some(other) => other != here && !zones[here.index()].near(other, x as i64, y as i64),
            None => true,
        };
        let mut edges = vec![0u8; w * h];
        for y in 0..h {
            for x in 0..w {
                let Some(here) = part(labels[y * w + x]) else { continue };
                let neighbours = [(x.wrapping_sub(1), y), (x + 1, y), (x, y.wrapping_sub(1)), (x, y + 1)];
                let edge =
                    neighbours.iter().any(|&(u, v)| u < w && v < h && differs(here, labels[v * w + u], x, y));
                edges[y * w + x] = u8::from(edge);
            }
        }
        edges
    }

    /// The silhouette (row-major `height × width`, 1 on the body).
    pub fn mask(&self) -> Vec<u8> {
        self.labels().iter().map(|&label| u8::from(label != BACKGROUND)).collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::{BodyModel, Camera, Facing, Joint, Part, Pose, Projection};

    #[test]
    fn edges_ring_the_silhouette_and_separate_overlapping_limbs() {
        let camera = Camera::new(160, 120).unwrap();
        let model = BodyModel::new(100.0, 1.0).unwrap();
        let mut pose = Pose::standing(80.0, 60.0);
        pose.set(Joint::ShoulderR, 10.0);
        let projection = Projection::render(&model, &pose, &camera, Facing::Right);
        let (edges, mask) = (projection.edges(), projection.mask());
        for y in 1..119 {
            for x in 1..159 {
                let i = y * 160 + x;
                let on_silhouette = mask[i] == 1
                    && [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                        .iter()
                        .any(|&(u, v)| mask[v * 160 + u] == 0);
                if on_silhouette {
                    assert_eq!(edges[i], 1, "({x}, {y}) on the silhouette");
                }
                assert!(edges[i] <= mask[i]);
            }
        }
        // The near arm hangs over the torso: its outline there is an edge, inside the torso.
        let forearm = projection.part(Part::ForearmR).centroid();
        let row = forearm.y.round() as usize;
        let inner = (0..160).filter(|&x| edges[row * 160 + x] == 1).count();
        assert!(inner >= 4, "{inner} edge pixels across row {row}");
    }
}
