//! Arrays in and out: a vector argument checked (type, dtype, shape, finite) before any of
//! it reaches the plant, so that bad input is a Python exception naming what is wrong and
//! never a panic; vectors and matrices out as numpy arrays.
use numpy::{PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray};
use numpy::{PyUntypedArrayMethods, ToPyArray};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Reads `a` into `out` (length `n`): a numpy float64 array of shape `(n,)`, or a list or
/// tuple of `n` numbers; every value finite. `what` names the argument, `names` the
/// elements (joint names) in the messages.
pub fn read_vector(
    a: &Bound<'_, PyAny>,
    n: usize,
    what: &str,
    names: &[String],
    out: &mut Vec<f64>,
) -> PyResult<()> {
    out.clear();
    if let Ok(arr) = a.cast::<PyUntypedArray>() {
        let dt = arr.dtype();
        if !dt.is_equiv_to(&numpy::dtype::<f64>(a.py())) {
            return Err(PyTypeError::new_err(format!(
                "{what} must be a float64 array, got dtype {} (convert it with \
                 numpy.asarray({what}, dtype=numpy.float64))",
                dt.str()?
            )));
        }
        if arr.shape() != [n] {
            return Err(PyValueError::new_err(format!(
                "{what} must have shape ({n},) (one value per joint), got {}",
                shape(arr.shape())
            )));
        }
        let f = arr.cast::<PyArray1<f64>>()?.readonly();
        out.extend(f.as_array().iter().copied());
    } else if a.is_instance_of::<pyo3::types::PyList>()
        || a.is_instance_of::<pyo3::types::PyTuple>()
    {
        let v: Vec<f64> = a
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{what} must be a sequence of numbers")))?;
        if v.len() != n {
            return Err(PyValueError::new_err(format!(
                "{what} must have {n} values (one per joint), got {}",
                v.len()
            )));
        }
        *out = v;
    } else {
        return Err(PyTypeError::new_err(format!(
            "{what} must be a numpy float64 array of shape ({n},), got {}",
            a.get_type().name()?
        )));
    }
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        let name = names.get(k).map_or(String::new(), |s| format!(" ({s})"));
        return Err(PyValueError::new_err(format!(
            "{what}[{k}]{name} is {}: every value must be finite",
            out[k]
        )));
    }
    Ok(())
}

/// A shape as Python writes it: `(6,)`, `(7, 1)`.
fn shape(s: &[usize]) -> String {
    match s {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A vector as a new numpy array.
pub fn vec1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A 3-vector as a numpy array.
pub fn v3<'py>(py: Python<'py>, v: &nalgebra::Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A nalgebra matrix as a numpy array of its shape (row-major).
pub fn mat<'py, R: nalgebra::Dim, C: nalgebra::Dim, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>>
where
    S: nalgebra::RawStorage<f64, R, C>,
{
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("rows of equal length")
}

/// Row-major numbers as a `(rows, cols)` numpy array.
pub fn table<'py>(
    py: Python<'py>,
    data: &[f64],
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = if cols == 0 { 0 } else { data.len() / cols };
    data.to_pyarray(py).reshape([rows, cols])
}
