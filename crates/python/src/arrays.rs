//! NumPy arrays in and out: fresh arrays filled by Rust (one allocation and a copy, no
//! per-element Python objects), and inputs read as contiguous `f32`/`f64` arrays of the
//! shape a call needs, converted by NumPy first when they are lists or of another dtype.

use numpy::{Element, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyAnyMethods;

/// A new `rows × cols` array whose data `fill` writes (row-major).
pub fn new2<'py, T: Element + Copy + Default>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    fill: impl FnOnce(&mut [T]),
) -> Bound<'py, PyArray2<T>> {
    let a = PyArray2::<T>::zeros(py, [rows, cols], false);
    // SAFETY: the array was created just above and is referenced nowhere else; a fresh
    // C-ordered array is contiguous and aligned.
    if let Ok(s) = unsafe { a.as_slice_mut() } {
        fill(s);
    }
    a
}

/// A new 1-D array of `n` values that `fill` writes.
pub fn new1<'py, T: Element + Copy + Default>(
    py: Python<'py>,
    n: usize,
    fill: impl FnOnce(&mut [T]),
) -> Bound<'py, PyArray1<T>> {
    let a = PyArray1::<T>::zeros(py, n, false);
    // SAFETY: as in `new2`.
    if let Ok(s) = unsafe { a.as_slice_mut() } {
        fill(s);
    }
    a
}

/// `obj` as a C-contiguous NumPy array of `T` (`dtype` its NumPy name): itself when it
/// already is one, else `numpy.ascontiguousarray(obj, dtype)`.
pub fn contiguous<'py, T: Element>(
    obj: &Bound<'py, PyAny>,
    dtype: &str,
    what: &str,
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<T>>() {
        if a.is_c_contiguous() {
            return Ok(a.clone());
        }
    }
    let np = obj.py().import("numpy")?;
    let converted = np
        .getattr("ascontiguousarray")?
        .call1((obj, dtype))
        .map_err(|e| PyValueError::new_err(format!("{what}: not convertible to {dtype}: {e}")))?;
    converted
        .cast_into::<PyArrayDyn<T>>()
        .map_err(|_| PyValueError::new_err(format!("{what}: not convertible to {dtype}")))
}

/// A batch of rows of `cols` values: a 2-D `(N, cols)` array, or one 1-D row of `cols`
/// (`single` true). Returns the data (copied, so that the GIL can be released while it is
/// used), the row count and whether it was a single row.
pub fn rows<T: Element + Copy>(
    obj: &Bound<'_, PyAny>,
    dtype: &str,
    cols: usize,
    what: &str,
) -> PyResult<(Vec<T>, usize, bool)> {
    let a = contiguous::<T>(obj, dtype, what)?;
    let shape = a.shape().to_vec();
    let (n, single) = match shape.as_slice() {
        [c] if *c == cols => (1, true),
        [n, c] if *c == cols => (*n, false),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{what}: expected shape (N, {cols}) or ({cols},), got {shape:?}"
            )))
        }
    };
    let ro = a.readonly();
    let data = ro
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{what}: array is not contiguous")))?
        .to_vec();
    Ok((data, n, single))
}
