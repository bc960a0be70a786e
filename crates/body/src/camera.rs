//! The pinhole camera, `x_img = M X / z`.
//!
//! # Coordinate system
//! Camera coordinates: `x` to image right, `y` down, `z` along the optical axis, away from the
//! camera, in model units (pixels at the walking plane). The walking plane lies at depth
//! `z = focal`, so a point on it projects at one pixel per unit; a limb nearer the camera
//! (smaller `z`) projects larger. Image coordinates are pixels with the origin at the top-left
//! and pixel `(i, j)` centred at `(i, j)`, OpenCV's convention.

use nalgebra::{Matrix3x4, Point2, Point3, Vector2};

use crate::error::{BodyError, check_range};

/// Largest image side accepted, in pixels.
pub const MAX_IMAGE_SIDE: usize = 16_384;

/// A pinhole camera looking at the walking plane.
///
/// ```
/// use gaitrs_body::Camera;
/// let camera = Camera::new(384, 288).unwrap();
/// assert_eq!(camera.focal(), 480.0); // the image diagonal: a "normal" lens
/// assert_eq!(camera.principal_point(), (191.5, 143.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    width: usize,
    height: usize,
    focal: f64,
    cx: f64,
    cy: f64,
}

impl Camera {
    /// A camera with a "normal" lens (focal length equal to the image diagonal, a 53° diagonal
    /// field of view) and the principal point at the image centre.
    pub fn new(width: usize, height: usize) -> Result<Camera, BodyError> {
        let (w, h) = (width as f64, height as f64);
        let diagonal = (w * w + h * h).sqrt(); // in f64: no overflow for any usize
        let (cx, cy) = ((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0);
        Camera::with_intrinsics(width, height, diagonal, cx, cy)
    }

    /// A camera with the given focal length (pixels) and principal point (pixels).
    pub fn with_intrinsics(
        width: usize,
        height: usize,
        focal: f64,
        cx: f64,
        cy: f64,
    ) -> Result<Camera, BodyError> {
        let side = MAX_IMAGE_SIDE as f64;
        check_range("width", width as f64, 1.0, side)?;
        check_range("height", height as f64, 1.0, side)?;
        check_range("focal", focal, 1.0, 1.0e7)?;
        check_range("cx", cx, -side, 2.0 * side)?;
        check_range("cy", cy, -side, 2.0 * side)?;
        Ok(Camera { width, height, focal, cx, cy })
    }

    /// Image width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Focal length in pixels; also the depth of the walking plane in model units.
    pub fn focal(&self) -> f64 {
        self.focal
    }

    /// The principal point `(cx, cy)` in pixels.
    pub fn principal_point(&self) -> (f64, f64) {
        (self.cx, self.cy)
    }

    /// The projection matrix `M = K [I | 0]`.
    pub fn matrix(&self) -> Matrix3x4<f64> {
        Matrix3x4::new(
            self.focal, 0.0, self.cx, 0.0, //
            0.0, self.focal, self.cy, 0.0, //
            0.0, 0.0, 1.0, 0.0,
        )
    }

    /// Projects a point in camera coordinates to the image: `M X / z`. A point at or behind the
    /// camera's centre (possible only with a focal length below the body's own depth, the person
    /// nearer the camera than their breadth) is taken at [`Camera::nearest_depth`], so that
    /// every image point is finite, if meaningless.
    pub fn project(&self, point: &Point3<f64>) -> Point2<f64> {
        let h =
            self.matrix() * Point3::new(point.x, point.y, point.z.max(self.nearest_depth())).to_homogeneous();
        Point2::new(h.x / h.z, h.y / h.z)
    }

    /// The image radius of a sphere of radius `radius` centred at depth `z` (taken at least at
    /// [`Camera::nearest_depth`], as in [`Camera::project`]).
    pub fn project_radius(&self, radius: f64, z: f64) -> f64 {
        self.focal * radius / z.max(self.nearest_depth())
    }

    /// The nearest depth projected, a thousandth of the focal length: the walking plane lies at
    /// the focal length, so no body of a sane camera comes near it.
    pub fn nearest_depth(&self) -> f64 {
        1e-3 * self.focal
    }

    /// Camera coordinates of the pelvis centre for a pose at image `(x, y)`.
    ///
    /// The contract puts `(x, y)` at the image midpoint of the two hip joint centres, which
    /// sit `± hip_half_spacing` from the pelvis centre in depth; under perspective that
    /// midpoint is not the image of the pelvis centre, so the offset from the principal point
    /// is shrunk by `1 − d²/f²` to place it exactly.
    pub fn pelvis_position(&self, x: f64, y: f64, hip_half_spacing: f64) -> Point3<f64> {
        let shrink = 1.0 - (hip_half_spacing / self.focal).powi(2);
        let offset = Vector2::new(x - self.cx, y - self.cy) * shrink;
        Point3::new(offset.x, offset.y, self.focal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_walking_plane_projects_at_one_pixel_per_unit() {
        let camera = Camera::new(352, 240).unwrap();
        let pelvis = camera.pelvis_position(100.0, 80.0, 0.0);
        let p = camera.project(&(pelvis + nalgebra::Vector3::new(3.0, -7.0, 0.0)));
        assert!((p.x - 103.0).abs() < 1e-12 && (p.y - 73.0).abs() < 1e-12);
        assert_eq!(camera.project_radius(5.0, camera.focal()), 5.0);
    }

    #[test]
    fn a_point_behind_the_camera_projects_finite() {
        let camera = Camera::with_intrinsics(1, 1, 1.0, 0.0, 0.0).unwrap();
        for z in [0.0, -5.0, 1e-300] {
            let p = camera.project(&Point3::new(2.0, -3.0, z));
            assert!(
                p.x.is_finite() && p.y.is_finite() && camera.project_radius(4.0, z).is_finite(),
                "z = {z}"
            );
        }
    }

    #[test]
    fn rejects_degenerate_cameras() {
        assert!(Camera::new(0, 10).is_err());
        assert!(Camera::with_intrinsics(10, 10, f64::NAN, 5.0, 5.0).is_err());
        assert!(Camera::with_intrinsics(10, 10, 0.5, 5.0, 5.0).is_err());
    }
}
