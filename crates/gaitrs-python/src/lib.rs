//! `gaitrs._native`: the Python face of the gaitrs crates. Every PyO3 type, numpy conversion
//! and error mapping lives in this crate; the crates it wraps know nothing of Python.

use pyo3::prelude::*;

mod build;
mod config;
mod errors;
mod evaluate;
mod footing;
mod halo;
mod identity;
mod image;
mod lowpass;
mod model;
mod number;
mod outline;
mod pose;
mod render;
mod shadow;
mod track;

/// The private native module under the `gaitrs` package.
#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::install_panic_hook();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add("JOINT_NAMES", gaitrs_body::Joint::ALL.map(|joint| joint.name()))?;
    module.add("JOINT_MOTION_RANGES", gaitrs_body::Joint::ALL.map(|joint| joint.motion_range()))?;
    module.add("PART_NAMES", gaitrs_body::Part::ALL.map(|part| part.name()))?;
    module.add("STATURE_RANGE", gaitrs_body::STATURE_RANGE)?;
    module.add_class::<model::PyBodyModel>()?;
    module.add_class::<model::PyCamera>()?;
    module.add_class::<pose::PyPose>()?;
    module.add_class::<track::PyTracker>()?;
    module.add_class::<identity::PyLabeller>()?;
    module.add_class::<footing::PyFloor>()?;
    module.add_class::<config::PyTrackConfig>()?;
    module.add_class::<evaluate::PyPefConfig>()?;
    module.add_class::<evaluate::PyObservation>()?;
    module.add_class::<evaluate::PyEvaluation>()?;
    module.add_class::<evaluate::PyScore>()?;
    module.add_function(wrap_pyfunction!(evaluate::evaluate, module)?)?;
    module.add_function(wrap_pyfunction!(build::fit_width, module)?)?;
    module.add_function(wrap_pyfunction!(render::render, module)?)?;
    module.add_function(wrap_pyfunction!(outline::draw_label_outline, module)?)?;
    module.add_function(wrap_pyfunction!(halo::halo_blends, module)?)?;
    module.add_function(wrap_pyfunction!(shadow::shadow_pixels, module)?)?;
    module.add_function(wrap_pyfunction!(lowpass::lowpass, module)?)?;
    module.add_function(wrap_pyfunction!(render::landmarks, module)?)?;
    module.add_function(wrap_pyfunction!(render::place_on_floor, module)?)?;
    module.add_function(wrap_pyfunction!(errors::_panic_for_test, module)?)?;
    Ok(())
}
