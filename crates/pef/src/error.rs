//! Errors of the pose evaluation function.

use gaitrs_body::Shown;
use thiserror::Error;

/// What can be wrong with a frame's observation or the PEF's configuration.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PefError {
    /// An image buffer does not hold `width × height` pixels.
    #[error("{name} holds {len} pixels, but the image is {width}x{height} ({} pixels)", width * height)]
    SizeMismatch {
        /// Which image.
        name: &'static str,
        /// Pixels held.
        len: usize,
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
    },
    /// The mask and the edge map differ in shape.
    #[error("mask is {mask:?} (height, width) but edges is {edges:?}")]
    ShapeMismatch {
        /// (height, width) of the mask.
        mask: (usize, usize),
        /// (height, width) of the edge map.
        edges: (usize, usize),
    },
    /// The observation and the camera differ in image size.
    #[error("the frame is {frame:?} (width, height) but the camera's image is {camera:?}")]
    CameraMismatch {
        /// (width, height) of the frame.
        frame: (usize, usize),
        /// (width, height) of the camera.
        camera: (usize, usize),
    },
    /// An empty image or one too large.
    #[error("an image must be 1 to {max} pixels on a side, got {width}x{height}")]
    BadImageSize {
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
        /// Largest side accepted.
        max: usize,
    },
    /// A configuration value outside its valid range.
    #[error("config {name} = {} is outside its valid range [{min}, {max}]", Shown(*.value))]
    BadConfig {
        /// The field's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
}
