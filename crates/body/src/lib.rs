//! The body model of gaitrs: 14 rigid parts (truncated cones with spherical ends, and a
//! sphere for the head) on a kinematic tree rooted at the pelvis, posed by the 12-DOF state
//! `P = (x, y, θ1 … θ10)` of Ning et al. (2004) and projected through a pinhole camera.
//!
//! The angle convention, left/right and walking directions are the contract of
//! `method.md` §7; see [`Pose`]. Coordinates are documented in [`model`], [`camera`] and
//! [`cone`].
//!
//! ```
//! use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose, Projection};
//! let camera = Camera::new(384, 288).unwrap();
//! let model = BodyModel::new(200.0, 1.0).unwrap();
//! let mut pose = Pose::standing(192.0, 140.0);
//! pose.set(Joint::HipR, 25.0);
//! pose.set(Joint::KneeR, 10.0);
//! let projection = Projection::render(&model, &pose, &camera, Facing::Right);
//! let angles = projection.landmarks().measured_angles(Facing::Right);
//! assert!((angles[Joint::HipR.index()] - 25.0).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

pub mod camera;
pub mod cone;
pub mod direction;
mod edges;
mod error;
pub mod floor;
mod hiders;
mod joint;
mod joint_zones;
pub mod kinematics;
mod landmarks;
pub mod model;
mod outline;
mod part;
mod pose;
mod projection;
pub mod proportions;
pub mod raster;

pub use camera::{Camera, MAX_IMAGE_SIDE};
pub use cone::ProjectedCone;
pub use direction::Direction;
pub use error::{BodyError, Shown};
pub use joint::{JOINT_COUNT, Joint};
pub use joint_zones::JointZones;
pub use kinematics::Skeleton;
pub use landmarks::{Landmarks, SideLandmarks, segment_phi};
pub use model::{BodyModel, PartGeometry, STATURE_RANGE, WIDTH_RANGE};
pub use outline::Outlines;
pub use part::{LimbClass, PART_COUNT, Part, Side};
pub use pose::{Facing, MAX_POSITION, Pose};
pub use projection::{BACKGROUND, BoundaryPixel, PartProjection, Projection, painter_order};
pub use raster::Spans;
