//! The tracker of gaitrs: the hierarchical search of Ning et al. (2004), Sec. 5 — the global
//! position first, from the foreground centroid and a search of the window around it, then each
//! joint angle along each chain from the root by force-driven refinement (Algorithm 1).
//! Method and decisions: method.md §5.

#![warn(missing_docs)]

pub mod build;
mod config;
pub mod lowpass;

pub mod footing;
pub mod identity;
pub mod objective;
pub mod occlusion;
pub mod particle;
pub mod polish;
pub mod position;
pub mod refine;
pub mod rhythm;
mod tracker;

pub use config::{ConfigError, TrackConfig, frame_change};
pub use lowpass::{Butterworth, LowpassError};
pub use rhythm::Rhythm;
pub use tracker::{History, Status, Step, Tracker};
