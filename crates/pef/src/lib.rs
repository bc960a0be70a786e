//! The pose evaluation function (PEF) of gaitrs: boundary and region matching of a projected
//! body model against a frame's foreground mask and edge map (Ning et al. 2004, Sec. 4;
//! method.md §4).
//!
//! An [`Observation`] is built once per frame; an [`Evaluator`] scores projections of the body
//! model against it, per part and for the whole body, with the forces Algorithm 1 follows.
//!
//! ```
//! use gaitrs_body::{BodyModel, Camera, Facing, Pose, Projection};
//! use gaitrs_pef::{Evaluator, Observation, PefConfig};
//! let camera = Camera::new(96, 96).unwrap();
//! let model = BodyModel::new(80.0, 1.0).unwrap();
//! let projection = Projection::render(&model, &Pose::standing(48.0, 50.0), &camera, Facing::Right);
//! let mask: Vec<u8> = projection.labels().iter().map(|&l| u8::from(l != 0)).collect();
//! let edges = vec![0u8; 96 * 96];
//! let observation = Observation::new(&mask, &edges, 96, 96, 10.0).unwrap();
//! let mut evaluator = Evaluator::new(PefConfig::default()).unwrap();
//! let evaluation = evaluator.evaluate(&observation, &projection);
//! assert_eq!(evaluation.body.region_error, 0.0); // the model lies wholly on its own mask
//! ```

#![warn(missing_docs)]

pub mod boundary;
mod config;
mod error;
mod evaluate;
mod observation;
pub mod region;

pub use config::{MAX_MU, PefConfig};
pub use error::PefError;
pub use evaluate::{Evaluation, Evaluator, Score};
pub use gaitrs_body::Direction;
pub use observation::{MAX_SIDE, Observation};
