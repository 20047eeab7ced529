//! Reading and writing numpy arrays. The Python layer has already made every array a
//! C-contiguous float64 array; here shapes are checked and errors name the argument.

use crate::errors::argument;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// The rows of a `(n, cols)` array (or a single row of shape `(cols,)` when `allow_1d`).
pub fn rows(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    cols: usize,
    allow_1d: bool,
) -> PyResult<Vec<Vec<f64>>> {
    let shape = a.shape().to_vec();
    let ok = (shape.len() == 2 && shape[1] == cols)
        || (allow_1d && shape.len() == 1 && shape[0] == cols);
    if !ok {
        return Err(argument(
            name,
            format!(
                "expected shape (n, {cols}){}, got {shape:?}",
                if allow_1d {
                    format!(" or ({cols},)")
                } else {
                    String::new()
                }
            ),
        ));
    }
    let data = a
        .as_slice()
        .map_err(|_| argument(name, "the array must be C-contiguous"))?;
    Ok(data.chunks_exact(cols).map(<[f64]>::to_vec).collect())
}

/// A flat contiguous view with its shape.
pub fn flat<'a>(
    name: &str,
    a: &'a PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<(&'a [f64], Vec<usize>)> {
    let shape = a.shape().to_vec();
    let data = a
        .as_slice()
        .map_err(|_| argument(name, "the array must be C-contiguous"))?;
    Ok((data, shape))
}

/// A new numpy array of `shape` owning `data` (float64, or int64 for counts and indices).
pub fn array<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let a: Bound<'py, PyArray1<T>> = data.into_pyarray(py);
    Ok(a.reshape(shape.to_vec())?.into_any())
}
