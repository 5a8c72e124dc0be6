//! Library errors as Python exceptions.
//!
//! The message is the library's, with every cause of its chain that the
//! message does not already quote appended after ": ". A failure to read or
//! write a file is an `OSError` (`FileNotFoundError`, `PermissionError`);
//! everything else the library refuses is a `ValueError`.

use h2hev::cycle::CycleError;
use h2hev::maps::MapError;
use h2hev::study::StudyError;
use h2hev::vehicle::ParamsError;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyValueError};
use pyo3::PyErr;
use std::error::Error;
use std::io::ErrorKind;

/// The Python exception of a library error.
pub fn to_py(err: &(dyn Error + 'static)) -> PyErr {
    let message = message(err);
    match io_kind(err) {
        Some(ErrorKind::NotFound) => PyFileNotFoundError::new_err(message),
        Some(ErrorKind::PermissionDenied) => PyPermissionError::new_err(message),
        Some(_) => PyOSError::new_err(message),
        None => PyValueError::new_err(message),
    }
}

/// `err` with the causes its text does not already hold.
fn message(err: &(dyn Error + 'static)) -> String {
    let mut text = err.to_string();
    let mut cause = err.source();
    while let Some(c) = cause {
        let line = c.to_string();
        if !text.contains(&line) {
            text = format!("{text}: {line}");
        }
        cause = c.source();
    }
    text
}

/// The kind of the I/O failure in the chain of `err`, if there is one.
fn io_kind(err: &(dyn Error + 'static)) -> Option<ErrorKind> {
    let mut next = Some(err);
    while let Some(e) = next {
        if let Some(kind) = own_io_kind(e) {
            return Some(kind);
        }
        next = e.source();
    }
    None
}

/// The I/O failure of one error of the chain (the library keeps it as a
/// field, not as a source).
fn own_io_kind(e: &(dyn Error + 'static)) -> Option<ErrorKind> {
    if let Some(io) = e.downcast_ref::<std::io::Error>() {
        return Some(io.kind());
    }
    if let Some(StudyError::MissingInput { .. }) = e.downcast_ref() {
        return Some(ErrorKind::NotFound);
    }
    let cause = if let Some(CycleError::Io { cause, .. }) = e.downcast_ref() {
        cause
    } else if let Some(ParamsError::Io { cause, .. }) = e.downcast_ref() {
        cause
    } else if let Some(MapError::Io { cause, .. }) = e.downcast_ref() {
        cause
    } else if let Some(StudyError::Io { cause, .. }) = e.downcast_ref() {
        cause
    } else {
        return None;
    };
    Some(cause.kind())
}
