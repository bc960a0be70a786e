//! Rust errors as the Python exceptions of `gaitrs.errors`, and panics kept out of Python.
//!
//! **Decision (panics):** a panic in the core crates is a bug, but it must not reach Python as
//! pyo3's `PanicException`, a `BaseException` that `except Exception` does not catch (the
//! `gaitrs` command would die with a traceback, a notebook's loop would stop). Every binding
//! that runs the crates' code does so through [`guard`] or [`detach`], which catch the unwind
//! and raise `gaitrs.errors.InternalError` (a `GaitrsError` and a `RuntimeError`) with the
//! panic's message and place. The panic hook set with the module ([`install_panic_hook`])
//! records that place instead of printing to stderr, so the command's one line is all the user
//! sees; `RUST_BACKTRACE=1` has the usual report printed as well. This needs `panic = "unwind"`
//! (the default) in every profile a wheel is built with.

use std::any::Any;
use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use gaitrs_body::BodyError;
use gaitrs_pef::PefError;
use pyo3::PyErr;
use pyo3::prelude::*;

pyo3::import_exception!(gaitrs.errors, InvalidInputError);
pyo3::import_exception!(gaitrs.errors, InternalError);

/// A body-model error as `gaitrs.errors.InvalidInputError` (a `ValueError`).
pub fn body_error(error: BodyError) -> PyErr {
    InvalidInputError::new_err(error.to_string())
}

/// A PEF error as `gaitrs.errors.InvalidInputError` (a `ValueError`).
pub fn pef_error(error: PefError) -> PyErr {
    InvalidInputError::new_err(error.to_string())
}

/// An `InvalidInputError` with `message`.
pub fn invalid(message: String) -> PyErr {
    InvalidInputError::new_err(message)
}

thread_local! {
    /// Where the last panic on this thread happened, `file:line`, set by the panic hook.
    static PANIC_PLACE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Sets, once per process, the panic hook that records a panic's place for [`guard`] and
/// [`detach`] and prints the usual report only when `RUST_BACKTRACE` is set. (Each extension
/// module links its own copy of std, so this hook sees gaitrs's panics only.)
pub fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let report = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            let place = info.location().map(|l| format!("{}:{}", l.file(), l.line()));
            PANIC_PLACE.with(|last| *last.borrow_mut() = place);
            if std::env::var_os("RUST_BACKTRACE").is_some_and(|v| v != "0") {
                report(info);
            }
        }));
    });
}

/// A caught panic as `gaitrs.errors.InternalError`: its message and, when the hook saw it, its
/// place.
fn internal(payload: Box<dyn Any + Send>) -> PyErr {
    let message = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())
        .unwrap_or("a panic without a message");
    let place = PANIC_PLACE.with(|last| last.borrow_mut().take());
    let place = place.map_or_else(String::new, |p| format!(" at {p}"));
    InternalError::new_err(format!(
        "internal error in gaitrs{place}: {message} (a bug: please report it with the input that caused it)"
    ))
}

/// Runs `body`, a panic in it raised as `gaitrs.errors.InternalError`.
pub fn guard<T>(body: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    panic::catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|payload| Err(internal(payload)))
}

/// Runs `body` detached from the interpreter (the GIL released), a panic in it raised as
/// `gaitrs.errors.InternalError`.
pub fn detach<T: Send>(py: Python<'_>, body: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| panic::catch_unwind(AssertUnwindSafe(body))).map_err(internal)
}

/// Panics with `message`, attached (`detached=False`) or with the GIL released: the test that
/// a panic reaches Python as `InternalError`, through the same [`guard`] and [`detach`] as every
/// binding. Private (`gaitrs._native._panic_for_test`) and always compiled in, so the wheel the
/// tests run is the wheel users get.
#[pyfunction]
#[pyo3(signature = (message, detached = false))]
pub fn _panic_for_test(py: Python<'_>, message: String, detached: bool) -> PyResult<()> {
    if detached { detach(py, move || -> () { panic!("{message}") }) } else { guard(|| panic!("{message}")) }
}
