//! The body model: the 14 parts' shapes and joint offsets, scaled to one person.
//!
//! # Coordinate system
//! Model coordinates are camera-aligned and measured in *pixels at the walking plane* (the
//! sagittal plane through the pelvis centre, whose image scale is exactly one pixel per unit):
//! `x` to image right, `y` down, `z` away from the camera. The origin is the pelvis centre.
//! Each part has a local frame whose origin is its proximal joint and whose `+y` axis points
//! along the part, proximal to distal. The *canonical* model faces `+x`; its right side is
//! nearer the camera (`z < 0`).

use nalgebra::Vector3;

use crate::error::{BodyError, check_range};
use crate::part::{PART_COUNT, Part};
use crate::proportions::{self as p, radius};

/// Smallest and largest stature accepted, in pixels.
pub const STATURE_RANGE: (f64, f64) = (8.0, 20_000.0);
/// Smallest and largest width (build) factor accepted.
pub const WIDTH_RANGE: (f64, f64) = (0.3, 3.0);

/// One part's shape and attachment, in model units (pixels at the walking plane).
///
/// The shape is a truncated cone with spherical ends: the convex hull of two spheres, centred
/// at `start` and `end` (local coordinates) with radii `start_radius` and `end_radius`. A
/// sphere (the head) has `start == end`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartGeometry {
    /// Origin of this part's frame (its proximal joint) in its parent's frame.
    pub joint_offset: Vector3<f64>,
    /// Centre of the proximal sphere, local coordinates.
    pub start: Vector3<f64>,
    /// Centre of the distal sphere, local coordinates.
    pub end: Vector3<f64>,
    /// Radius of the proximal sphere.
    pub start_radius: f64,
    /// Radius of the distal sphere.
    pub end_radius: f64,
    /// The distal anatomical point (knee for the thigh, wrist for the forearm, toe for the
    /// foot), local coordinates.
    pub distal: Vector3<f64>,
}

/// A person-specific body model: generic proportions scaled to a stature and a build.
///
/// ```
/// use gaitrs_body::{BodyModel, Part};
/// let model = BodyModel::new(200.0, 1.0).unwrap();
/// assert_eq!(model.stature(), 200.0);
/// assert!((model.geometry(Part::ThighL).distal.y - 49.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BodyModel {
    stature: f64,
    width: f64,
    parts: [PartGeometry; PART_COUNT],
}

impl BodyModel {
    /// The generic model scaled to `stature` pixels (top of head to sole, standing, at the
    /// walking plane) with every radius multiplied by `width`, but the head's and the feet's:
    /// a build is girth, flesh and clothes, and the skull and the shoe keep their size (the
    /// feet: a decision, measured on the real indoor video). The lateral offsets (the hip and
    /// shoulder joints' spacing in depth) follow the stature alone: flesh and clothes do not
    /// move the joints apart. Scaled by the build too (1.1–1.6 as fitted), the far limbs stood
    /// too far back, so that perspective drew them too small and their feet too high: on the 24
    /// foreign walks of benchmarks/foreign_accuracy.py (true masks, the tracker's camera level
    /// at the walker's hips) near / far ankles 6.4 / 6.3° against 6.7 / 6.8°, hips 3.3 / 3.3°
    /// against 4.3 / 4.3° (3.4 / 3.4° with each frame's legs put the right way round), the legs
    /// the wrong way round in 1.3 % of the frames against 4.3 %.
    pub fn new(stature: f64, width: f64) -> Result<BodyModel, BodyError> {
        check_range("stature", stature, STATURE_RANGE.0, STATURE_RANGE.1)?;
        check_range("width", width, WIDTH_RANGE.0, WIDTH_RANGE.1)?;
        let parts = Part::ALL.map(|part| generic_geometry(part, stature, width));
        Ok(BodyModel { stature, width, parts })
    }

    /// Stature in pixels at the walking plane.
    pub fn stature(&self) -> f64 {
        self.stature
    }

    /// The width (build) factor.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The shape and attachment of one part.
    pub fn geometry(&self, part: Part) -> &PartGeometry {
        &self.parts[part.index()]
    }

    /// Half the distance between the hip joint centres, in model units.
    pub fn hip_half_spacing(&self) -> f64 {
        p::HIP_HALF_SPACING * self.stature
    }
}

/// Depth of a side's limbs in the canonical model: the right side is nearer (`z < 0`).
fn lateral(part: Part, half_spacing: f64) -> f64 {
    match part.side() {
        crate::Side::Right => -half_spacing,
        crate::Side::Left => half_spacing,
        crate::Side::Centre => 0.0,
    }
}

/// A limb-like part: a cone from the joint along `+y`.
fn along_y(offset: Vector3<f64>, length: f64, radii: (f64, f64), distal: f64) -> PartGeometry {
    PartGeometry {
        joint_offset: offset,
        start: Vector3::zeros(),
        end: Vector3::new(0.0, length, 0.0),
        start_radius: radii.0,
        end_radius: radii.1,
        distal: Vector3::new(0.0, distal, 0.0),
    }
}

/// The generic geometry of `part`, scaled by stature `h` and width factor `w`.
fn generic_geometry(part: Part, h: f64, w: f64) -> PartGeometry {
    let y = |fraction: f64| Vector3::new(0.0, fraction * h, 0.0);
    let r = |(a, b): (f64, f64)| (a * h * w, b * h * w);
    let hip = lateral(part, p::HIP_HALF_SPACING * h);
    let shoulder = lateral(part, p::SHOULDER_HALF_SPACING * h);
    match part {
        Part::LowerTorso => along_y(
            Vector3::zeros(),
            p::LOWER_TORSO_LENGTH * h,
            r(radius::LOWER_TORSO),
            p::LOWER_TORSO_LENGTH * h,
        ),
        Part::UpperTorso => along_y(
            y(p::LOWER_TORSO_LENGTH),
            p::UPPER_TORSO_CONE_LENGTH * h,
            r(radius::UPPER_TORSO),
            p::UPPER_TORSO_LENGTH * h,
        ),
        Part::Neck => {
            along_y(y(p::UPPER_TORSO_LENGTH), p::NECK_LENGTH * h, r(radius::NECK), p::NECK_LENGTH * h)
        }
        Part::Head => {
            let centre = y(p::HEAD_RADIUS);
            PartGeometry {
                joint_offset: y(p::NECK_LENGTH),
                start: centre,
                end: centre,
                start_radius: p::HEAD_RADIUS * h,
                end_radius: p::HEAD_RADIUS * h,
                distal: y(2.0 * p::HEAD_RADIUS),
            }
        }
        Part::ThighL | Part::ThighR => {
            along_y(Vector3::new(0.0, 0.0, hip), p::THIGH_LENGTH * h, r(radius::THIGH), p::THIGH_LENGTH * h)
        }
        Part::ShankL | Part::ShankR => {
            along_y(y(p::THIGH_LENGTH), p::SHANK_LENGTH * h, r(radius::SHANK), p::SHANK_LENGTH * h)
        }
        Part::FootL | Part::FootR => foot_geometry(h),
        Part::UpperArmL | Part::UpperArmR => along_y(
            Vector3::new(0.0, p::UPPER_TORSO_LENGTH * h, shoulder),
            p::UPPER_ARM_LENGTH * h,
            r(radius::UPPER_ARM),
            p::UPPER_ARM_LENGTH * h,
        ),
        Part::ForearmL | Part::ForearmR => along_y(
            y(p::UPPER_ARM_LENGTH),
            (p::FOREARM_LENGTH + p::HAND_REACH) * h,
            r(radius::FOREARM),
            p::FOREARM_LENGTH * h,
        ),
    }
}

/// The foot: its frame's `+y` runs heel → toe and its sole side is local `−x`; the heel
/// sphere is placed so that a flat foot's sole lies `ANKLE_HEIGHT` below the ankle and the
/// back of the heel `HEEL_BEHIND_ANKLE` behind it.
///
/// Its radii follow the stature alone, not the build (**decision**): a foot's length and
/// height scale with stature, and a broad figure or loose clothes widen the legs, not the shoe.
/// Scaled by the build, the real indoor video's walker (build 1.6, at the fit's cap) had feet
/// 60 % thicker than a foot of her stature, over her shoe and her trouser hem wherever they were
/// put, so the foot's S hardly told its angle: an ankle sat at its +35° limit in 31 % and 35 % of the two passes'
/// frames, 20 % and 19 % with this and the halo trim's fix (`gaitrs.halo`). On
/// benchmarks/track_accuracy.py's walkers every leg figure fell or held (with the failure
/// threshold measured again, `gaitrs_track::TrackConfig::failure_score`).
fn foot_geometry(h: f64) -> PartGeometry {
    let (heel_radius, toe_radius) = (radius::FOOT.0 * h, radius::FOOT.1 * h);
    let sole_drop = p::ANKLE_HEIGHT * h - heel_radius;
    let heel = Vector3::new(-sole_drop, heel_radius - p::HEEL_BEHIND_ANKLE * h, 0.0);
    let axis_length = p::FOOT_LENGTH * h - heel_radius - toe_radius;
    let toe = heel + Vector3::new(0.0, axis_length, 0.0);
    PartGeometry {
        joint_offset: Vector3::new(0.0, p::SHANK_LENGTH * h, 0.0),
        start: heel,
        end: toe,
        start_radius: heel_radius,
        end_radius: toe_radius,
        distal: toe,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_stature_and_width() {
        assert!(matches!(BodyModel::new(f64::NAN, 1.0), Err(BodyError::NotFinite { .. })));
        assert!(matches!(BodyModel::new(2.0, 1.0), Err(BodyError::OutOfRange { .. })));
        assert!(matches!(BodyModel::new(200.0, 0.0), Err(BodyError::OutOfRange { .. })));
        assert!(BodyModel::new(200.0, 1.2).is_ok());
    }

    #[test]
    fn the_build_leaves_the_feet_and_the_head_as_they_are() {
        let slim = BodyModel::new(180.0, 1.0).unwrap();
        let broad = BodyModel::new(180.0, 1.6).unwrap();
        for part in [Part::FootR, Part::FootL, Part::Head] {
            assert_eq!(slim.geometry(part), broad.geometry(part), "{part:?}");
        }
    }

    #[test]
    fn width_scales_radii_not_lengths_nor_the_joints_spacing() {
        let slim = BodyModel::new(180.0, 1.0).unwrap();
        let broad = BodyModel::new(180.0, 1.5).unwrap();
        for part in [Part::ThighR, Part::UpperArmL] {
            let (a, b) = (slim.geometry(part), broad.geometry(part));
            assert_eq!(a.end, b.end);
            assert_eq!(a.joint_offset, b.joint_offset);
            assert!((b.start_radius / a.start_radius - 1.5).abs() < 1e-12);
        }
        assert_eq!(slim.hip_half_spacing(), broad.hip_half_spacing());
    }
}
