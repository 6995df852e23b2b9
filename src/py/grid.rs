//! `uavplan.OccupancyGrid`: a NumPy array taken once into core storage, with the search
//! workspaces that repeated queries on it reuse.
use super::convert::{real, type_name};
use crate::grid::{distance, OccupancyGrid};
use crate::search::WorkspacePool;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::Arc;

/// A 2D or 3D occupancy grid, indexed [x, y] / [x, y, z], nonzero = blocked, taken once from an
/// array (bool/uint8 in one pass, other dtypes converted). Planners accept it
/// wherever they accept an array, and repeated queries on it reuse the search memory kept with
/// it. `shape`, `ndim`, `blocked_count`, `to_numpy()` and `inflate(radius)` (obstacles grown by `radius` cells,
/// exact Euclidean distance transform) answer questions about it.
#[pyclass(name = "OccupancyGrid", module = "uavplan", frozen)]
pub struct PyOccupancyGrid {
    pub grid: Arc<OccupancyGrid>,
    pub pool: Arc<WorkspacePool>,
}

impl PyOccupancyGrid {
    fn wrap(grid: OccupancyGrid) -> Self {
        Self {
            grid: Arc::new(grid),
            pool: Arc::new(WorkspacePool::default()),
        }
    }

    /// An OccupancyGrid as is, or a new one from an array-like.
    pub fn coerce(obj: &Bound<'_, PyAny>) -> PyResult<Py<PyOccupancyGrid>> {
        if let Ok(g) = obj.cast::<PyOccupancyGrid>() {
            return Ok(g.clone().unbind());
        }
        Py::new(obj.py(), Self::from_array(obj)?)
    }

    fn from_array(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        let py = obj.py();
        let np = py.import("numpy")?;
        let arr = np.call_method1("asarray", (obj,)).map_err(|_| {
            PyTypeError::new_err(format!(
                "grid: expected a 2D or 3D NumPy array (bool or numeric), got {}",
                type_name(obj)
            ))
        })?;
        let dtype = arr.getattr("dtype")?;
        let kind: String = dtype.getattr("kind")?.extract()?;
        if !"biufc".contains(kind.as_str()) || kind.is_empty() {
            return Err(PyTypeError::new_err(format!(
                "grid: dtype {} is not numeric; pass a bool array or numbers (nonzero = blocked)",
                dtype.str()?
            )));
        }
        let ndim: usize = arr.getattr("ndim")?.extract()?;
        if ndim != 2 && ndim != 3 {
            return Err(PyValueError::new_err(format!(
                "grid: must be 2D [x, y] or 3D [x, y, z], got an array with {ndim} dimensions"
            )));
        }
        let arr = if kind == "b" || dtype.getattr("name")?.extract::<String>()? == "uint8" {
            arr
        } else {
            arr.call_method1("__ne__", (0,))?
        };
        let grid = if let Ok(a) = arr.extract::<PyReadonlyArrayDyn<'_, bool>>() {
            build(a.shape(), &a.as_array().map(|&v| v))
        } else {
            let a = arr.extract::<PyReadonlyArrayDyn<'_, u8>>()?;
            build(a.shape(), &a.as_array().map(|&v| v != 0))
        }?;
        Ok(Self::wrap(grid))
    }
}

fn build(shape: &[usize], flags: &numpy::ndarray::ArrayD<bool>) -> PyResult<OccupancyGrid> {
    if shape.len() != 2 && shape.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "grid: must be 2D [x, y] or 3D [x, y, z], got an array with {} dimensions (shape {shape:?})",
            shape.len()
        )));
    }
    Ok(OccupancyGrid::from_blocked(shape, flags.iter().copied())?)
}

#[pymethods]
impl PyOccupancyGrid {
    #[new]
    fn new(array: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(g) = array.cast::<PyOccupancyGrid>() {
            let g = g.get();
            return Ok(Self {
                grid: g.grid.clone(),
                pool: g.pool.clone(),
            });
        }
        Self::from_array(array)
    }

    /// Shape of the grid, `(nx, ny)` or `(nx, ny, nz)`.
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.grid.shape())
    }

    #[getter]
    fn ndim(&self) -> usize {
        self.grid.ndim()
    }

    /// Number of blocked cells.
    #[getter]
    fn blocked_count(&self) -> usize {
        self.grid.blocked_count()
    }

    /// The grid as a new bool array indexed `[x, y]` / `[x, y, z]`, True = blocked.
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flags = self.grid.blocked_flags();
        Ok(PyArray1::from_vec(py, flags)
            .reshape(self.grid.shape().to_vec())?
            .into_any())
    }

    #[pyo3(signature = (dtype=None, copy=None))]
    fn __array__<'py>(
        &self,
        py: Python<'py>,
        dtype: Option<Bound<'py, PyAny>>,
        copy: Option<bool>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let _ = copy;
        let a = self.to_numpy(py)?;
        match dtype {
            Some(d) => a.call_method1("astype", (d,)),
            None => Ok(a),
        }
    }

    /// A grid whose obstacles are grown by a Euclidean `radius` in cells (a cell becomes blocked
    /// when a blocked cell's centre lies within `radius` of its centre). Computed with one exact
    /// distance transform; the interpreter is released meanwhile.
    fn inflate(&self, py: Python<'_>, radius: &Bound<'_, PyAny>) -> PyResult<Self> {
        let radius = real("radius", radius)?;
        let grid = self.grid.clone();
        let out = py.detach(move || distance::inflate(&grid, radius))?;
        Ok(Self::wrap(out))
    }

    fn __repr__(&self) -> String {
        format!(
            "OccupancyGrid(shape={:?}, blocked={})",
            self.grid.shape(),
            self.grid.blocked_count()
        )
    }
}
