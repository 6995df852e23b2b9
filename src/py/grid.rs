//! `uavplan.OccupancyGrid`: a NumPy array taken once into core storage, with the search
//! workspaces that repeated queries on it reuse.
use super::convert::{named, real, type_name};
use super::interrupt::detach;
use crate::grid::{distance, heights, OccupancyGrid};
use crate::search::WorkspacePool;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::Arc;

/// A 2D or 3D occupancy grid, taken once from a NumPy array into core storage.
///
/// Indexed `[x, y]` / `[x, y, z]`; cell `c` is the unit square (cube) centred on `c`. The array
/// is read in one pass: nonzero = blocked, or with `threshold` values >= threshold. Planners
/// accept it wherever they accept an array, and repeated queries on it reuse the search memory
/// kept with it (at most one workspace per thread, freed with the grid).
///
/// Parameters
/// ----------
/// array : array_like or OccupancyGrid
///     A 2D or 3D bool, integer or float array indexed `[x, y]` / `[x, y, z]`, every axis at
///     least one cell; an OccupancyGrid is shared as is.
/// threshold : float, optional
///     Values >= `threshold` are blocked (probabilities 0..1, ROS 0..100) instead of nonzero
///     ones.
/// unknown : {"blocked", "free"}, optional
///     What negative values (ROS -1) and NaN mean. Without it NaN is refused and negative
///     values are ordinary values.
///
/// Attributes
/// ----------
/// shape : tuple of int
///     `(nx, ny)` or `(nx, ny, nz)`, in cells.
/// ndim : int
///     2 or 3.
/// blocked_count : int
///     The number of blocked cells.
///
/// Raises
/// ------
/// TypeError
///     If `array` is not a real-number array, or `threshold` not a real number.
/// ValueError
///     If `array` is not 2D or 3D or has an empty axis, has NaN without `unknown`, `unknown`
///     is not "blocked" or "free", or `threshold`/`unknown` is given with an OccupancyGrid.
/// MemoryError
///     If the grid's storage cannot be allocated.
///
/// See Also
/// --------
/// uavplan.astar : A search on it.
///
/// Notes
/// -----
/// Converting an array is not interruptible (it runs at memory speed, line by line along the
/// last axis). `inflate` is a centre-distance inflation, not the `radius=` guarantee.
///
/// Examples
/// --------
/// >>> import numpy as np
/// >>> import uavplan
/// >>> g = uavplan.OccupancyGrid(np.array([[0, 1], [0, 0]]))
/// >>> g.shape, g.ndim, g.blocked_count
/// ((2, 2), 2, 1)
/// >>> uavplan.OccupancyGrid([[0.2, 0.9], [-1.0, 0.1]], threshold=0.65, unknown="blocked").blocked_count
/// 2
#[pyclass(name = "OccupancyGrid", module = "uavplan", frozen)]
pub struct PyOccupancyGrid {
    pub grid: Arc<OccupancyGrid>,
    pub pool: Arc<WorkspacePool>,
}

impl PyOccupancyGrid {
    fn wrap(grid: OccupancyGrid) -> Self {
        Self::shared(Arc::new(grid))
    }

    /// A grid around shared core storage, with its own search memory.
    pub fn shared(grid: Arc<OccupancyGrid>) -> Self {
        Self {
            grid,
            pool: Arc::new(WorkspacePool::default()),
        }
    }

    /// An OccupancyGrid as is, or a new one from an array-like (nonzero = blocked, NaN refused).
    pub fn coerce(obj: &Bound<'_, PyAny>) -> PyResult<Py<PyOccupancyGrid>> {
        if let Ok(g) = obj.cast::<PyOccupancyGrid>() {
            return Ok(g.clone().unbind());
        }
        Py::new(obj.py(), Self::from_array(obj, &Reading::default())?)
    }

    fn from_array(obj: &Bound<'_, PyAny>, reading: &Reading) -> PyResult<Self> {
        if obj.is_instance_of::<super::cost_grid::PyCostGrid>() {
            return Err(PyTypeError::new_err(
                "grid: got a CostGrid where an occupancy grid is expected; costs are planned on \
                 by astar, astar_many, shortest_path, shortest_path_many and cost_to_go \
                 (pass costs.occupancy for its walls alone)",
            ));
        }
        let py = obj.py();
        let np = py.import("numpy")?;
        if np
            .getattr("ma")?
            .call_method1("isMaskedArray", (obj,))?
            .is_truthy()?
        {
            return Err(PyTypeError::new_err(
                "grid: a masked array's mask would be ignored; pass grid.filled(1) to block the \
                 masked cells or grid.filled(0) to free them",
            ));
        }
        let arr = np.call_method1("asarray", (obj,)).map_err(|_| {
            PyTypeError::new_err(format!(
                "grid: expected a 2D or 3D NumPy array (bool, integer or float), got {}",
                type_name(obj)
            ))
        })?;
        let dtype = arr.getattr("dtype")?;
        let kind: String = dtype.getattr("kind")?.extract()?;
        if kind.is_empty() || !"biuf".contains(kind.as_str()) {
            return Err(PyTypeError::new_err(format!(
                "grid: dtype {} is not a real number type; pass a bool, integer or float array \
                 (nonzero = blocked, or >= threshold)",
                dtype.str()?
            )));
        }
        let ndim: usize = arr.getattr("ndim")?.extract()?;
        if ndim != 2 && ndim != 3 {
            return Err(PyValueError::new_err(format!(
                "grid: must be 2D [x, y] or 3D [x, y, z], got an array with {ndim} dimensions"
            )));
        }
        let arr = if dtype.getattr("isnative")?.extract()? {
            arr
        } else {
            arr.call_method1("astype", (dtype.call_method1("newbyteorder", ("=",))?,))?
        };
        Ok(Self::wrap(blocked_cells(&arr, reading)?))
    }
}

/// How array values become blocked cells: `>= threshold`, or nonzero without one; `unknown`
/// (Some(true) = blocked) decides negative values (ROS -1) and NaN. NaN without it is an error.
#[derive(Clone, Copy, Default)]
struct Reading {
    threshold: Option<f64>,
    /// The threshold for integer values (the Python int itself, or ceil(threshold) saturated),
    /// so integer comparisons are exact.
    integer_bound: Option<i128>,
    unknown: Option<bool>,
}

impl Reading {
    /// The `threshold=` and `unknown=` keywords; errors name them and what is accepted.
    fn new(
        threshold_arg: Option<&Bound<'_, PyAny>>,
        unknown: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let threshold = threshold_arg.map(|t| real("threshold", t)).transpose()?;
        if threshold.is_some_and(f64::is_nan) {
            return Err(PyValueError::new_err(
                "threshold: expected a real number (cells >= threshold are blocked), got nan",
            ));
        }
        let unknown = match unknown {
            None => None,
            Some(u) => {
                let accepted =
                    "expected \"blocked\", \"free\" or None (what negative values and NaN mean)";
                let name: String = u.extract().map_err(|_| {
                    PyTypeError::new_err(format!("unknown: {accepted}, got {}", type_name(u)))
                })?;
                match name.as_str() {
                    "blocked" => Some(true),
                    "free" => Some(false),
                    _ => {
                        return Err(PyValueError::new_err(format!(
                            "unknown: {accepted}, got {name:?}"
                        )))
                    }
                }
            }
        };
        // A Python int threshold is kept exact for integer grids (as a float it may round).
        let exact = threshold_arg.and_then(|t| t.extract::<i128>().ok());
        Ok(Self {
            threshold,
            integer_bound: exact.or(threshold.map(|t| t.ceil() as i128)),
            unknown,
        })
    }
}

/// A NumPy element type read straight from the array's memory.
trait Value: numpy::Element + Copy + Sync {
    /// Whether the cell is blocked; None for a NaN that `unknown` does not decide.
    fn blocked(self, r: &Reading) -> Option<bool>;
    /// Read without threshold or unknown: 1 for nonzero, and whether the value is NaN.
    fn plain(self) -> (u8, bool);
}

macro_rules! integer_value {
    ($($t:ty),*) => {$(
        impl Value for $t {
            #[inline]
            fn blocked(self, r: &Reading) -> Option<bool> {
                let v = self as i128;
                match (r.unknown, r.integer_bound) {
                    (Some(u), _) if v < 0 => Some(u),
                    (_, Some(b)) => Some(v >= b),
                    (_, None) => Some(v != 0),
                }
            }

            #[inline]
            fn plain(self) -> (u8, bool) {
                (u8::from(self != 0 as $t), false)
            }
        }
    )*};
}
integer_value!(u8, i8, i16, i32, i64, u16, u32, u64);

impl Value for bool {
    #[inline]
    fn blocked(self, r: &Reading) -> Option<bool> {
        (self as u8).blocked(r)
    }

    #[inline]
    fn plain(self) -> (u8, bool) {
        (u8::from(self), false)
    }
}

macro_rules! float_value {
    ($($t:ty),*) => {$(
        impl Value for $t {
            #[inline]
            fn blocked(self, r: &Reading) -> Option<bool> {
                // Compared in the array's own precision, as NumPy's `a >= threshold` does.
                match (r.unknown, r.threshold) {
                    (u, _) if self.is_nan() => u,
                    (Some(u), _) if self < 0.0 => Some(u),
                    (_, Some(t)) => Some(self >= t as $t),
                    (_, None) => Some(self != 0.0),
                }
            }

            #[inline]
            fn plain(self) -> (u8, bool) {
                (u8::from(self != 0.0), self.is_nan())
            }
        }
    )*};
}
float_value!(f32, f64);

/// The grid of a native-byte-order bool/integer/float array (float16 and long double go through
/// float64).
fn blocked_cells(arr: &Bound<'_, PyAny>, r: &Reading) -> PyResult<OccupancyGrid> {
    macro_rules! read_as {
        ($($t:ty),*) => {$(
            if let Ok(a) = arr.extract::<PyReadonlyArrayDyn<'_, $t>>() {
                return read(&a, r);
            }
        )*};
    }
    read_as!(bool, u8, i8, i16, i32, i64, u16, u32, u64, f32, f64);
    let wide = arr.call_method1("astype", ("float64",))?;
    read(&wide.extract::<PyReadonlyArrayDyn<'_, f64>>()?, r)
}

/// Reads the array line by line along its last axis straight into the grid's storage (a
/// contiguous line in one tight loop, any other through its strides), with the interpreter
/// released.
fn read<T: Value>(a: &PyReadonlyArrayDyn<'_, T>, r: &Reading) -> PyResult<OccupancyGrid> {
    let view = a.as_array();
    let shape = view.shape().to_vec();
    let (grid, nan) = a.py().detach(|| {
        let mut lanes = view.rows().into_iter();
        // (count, line, position in the line) of the NaN cells `unknown` does not decide.
        let mut nan = (0usize, 0usize, 0usize);
        let grid = OccupancyGrid::from_lines(&shape, |i, out| {
            let Some(lane) = lanes.next() else { return };
            let found = match lane.as_slice() {
                Some(src) => fill_line(src.iter().copied(), out, r),
                None => fill_line(lane.iter().copied(), out, r),
            };
            if let Some((count, first)) = found {
                if nan.0 == 0 {
                    (nan.1, nan.2) = (i, first);
                }
                nan.0 += count;
            }
        });
        (grid, nan)
    });
    let grid = grid?;
    let (nan_count, line, first) = nan;
    if nan_count > 0 {
        let mut at = vec![first];
        let mut rest = line;
        for &n in shape[..shape.len() - 1].iter().rev() {
            at.push(rest % n);
            rest /= n;
        }
        at.reverse();
        return Err(PyValueError::new_err(format!(
            "grid: {nan_count} NaN cell(s), the first at {at:?}; say what NaN means with \
             unknown=\"blocked\" or unknown=\"free\" (which also decides negative values)"
        )));
    }
    Ok(grid)
}

/// Writes one line of values into `out` (nonzero = blocked); the count of NaN cells that
/// `unknown` does not decide and the position of the first, if any (they are written blocked).
#[inline]
fn fill_line<T: Value>(
    values: impl Iterator<Item = T> + Clone,
    out: &mut [u8],
    r: &Reading,
) -> Option<(usize, usize)> {
    let mut nan = false;
    if r.threshold.is_none() && r.unknown.is_none() {
        for (o, v) in out.iter_mut().zip(values.clone()) {
            let (b, n) = v.plain();
            *o = b;
            nan |= n;
        }
    } else {
        for (o, v) in out.iter_mut().zip(values.clone()) {
            let b = v.blocked(r);
            *o = u8::from(b.unwrap_or(true));
            nan |= b.is_none();
        }
    }
    if !nan {
        return None;
    }
    let mut undecided = values.enumerate().filter(|(_, v)| v.blocked(r).is_none());
    let first = undecided.next().map_or(0, |(i, _)| i);
    Some((1 + undecided.count(), first))
}

#[pymethods]
impl PyOccupancyGrid {
    #[new]
    #[pyo3(signature = (array, *, threshold=None, unknown=None))]
    fn new(
        array: &Bound<'_, PyAny>,
        threshold: Option<&Bound<'_, PyAny>>,
        unknown: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let reading = Reading::new(threshold, unknown)?;
        if let Ok(g) = array.cast::<PyOccupancyGrid>() {
            if threshold.is_some() || unknown.is_some() {
                let given = if threshold.is_some() {
                    "threshold"
                } else {
                    "unknown"
                };
                return Err(PyValueError::new_err(format!(
                    "{given}: the grid is already an OccupancyGrid, its cells already taken; \
                     threshold and unknown apply to arrays (pass the array instead)"
                )));
            }
            let g = g.get();
            return Ok(Self {
                grid: g.grid.clone(),
                pool: g.pool.clone(),
            });
        }
        Self::from_array(array, &reading)
    }

    /// Shape of the grid, `(nx, ny)` or `(nx, ny, nz)`, in cells.
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.grid.shape())
    }

    /// Number of dimensions: 2 or 3.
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
    ///
    /// Returns
    /// -------
    /// numpy.ndarray of bool
    ///     A new array of `shape`.
    ///
    /// Examples
    /// --------
    /// >>> import uavplan
    /// >>> uavplan.OccupancyGrid([[0, 3], [0, 0]]).to_numpy().tolist()
    /// [[False, True], [False, False]]
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flags = self.grid.blocked_flags()?;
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
        super::convert::with_dtype(self.to_numpy(py)?, dtype)
    }

    /// A grid whose obstacles are grown by a Euclidean `radius`, measured between cell centres.
    ///
    /// A cell becomes blocked when a blocked cell's centre lies within `radius` of its centre.
    /// Not a clearance guarantee for segments (a path on it can pass closer than `radius` to a
    /// blocked square); for that, pass `radius=` to the planners. Computed with one exact
    /// distance transform; the interpreter is released meanwhile and Ctrl-C interrupts it.
    ///
    /// Parameters
    /// ----------
    /// radius : float
    ///     The inflation in cells, finite and >= 0.
    ///
    /// Returns
    /// -------
    /// OccupancyGrid
    ///     A new grid.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     If `radius` is not a real number.
    /// ValueError
    ///     If `radius` is negative or not finite.
    /// KeyboardInterrupt
    ///     On Ctrl-C.
    ///
    /// Examples
    /// --------
    /// >>> import uavplan
    /// >>> uavplan.OccupancyGrid([[0, 1], [0, 0]]).inflate(1.0).to_numpy().tolist()
    /// [[True, True], [False, True]]
    fn inflate(&self, py: Python<'_>, radius: &Bound<'_, PyAny>) -> PyResult<Self> {
        let radius = real("radius", radius)?;
        let grid = &*self.grid;
        let out = detach(py, |stop| distance::inflate(grid, radius, stop))?;
        Ok(Self::wrap(out))
    }

    /// The derived 3D grid of heights (`grid::heights`), for method 3's `min_agl` and `ceiling`.
    ///
    /// Also blocked: within `ceil(min_agl)` voxels above a blocked voxel of the same column, and
    /// above `floor(ceiling - 0.5)`, so that a path keeping off its blocked cubes keeps
    /// `min_agl` above the ground and stays below `ceiling`.
    ///
    /// Parameters
    /// ----------
    /// min_agl : float, optional
    ///     The height to keep above the ground, in cells (default 0).
    /// ceiling : float, optional
    ///     The highest z to fly at, in cells (default: none).
    ///
    /// Returns
    /// -------
    /// OccupancyGrid
    ///     A new grid.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     If a value is not a real number.
    /// ValueError
    ///     If the grid is not 3D, or a value is negative or not finite.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> import uavplan
    /// >>> ground = np.zeros((1, 1, 5), dtype=bool)
    /// >>> ground[..., 0] = True
    /// >>> uavplan.OccupancyGrid(ground).with_heights(min_agl=1.5).to_numpy()[0, 0].tolist()
    /// [True, True, True, False, False]
    #[pyo3(signature = (min_agl=None, ceiling=None))]
    fn with_heights(
        &self,
        py: Python<'_>,
        min_agl: Option<&Bound<'_, PyAny>>,
        ceiling: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let min_agl = min_agl
            .map(|v| real("min_agl", v))
            .transpose()?
            .unwrap_or(0.0);
        let ceiling = ceiling.map(|v| real("ceiling", v)).transpose()?;
        let grid = &*self.grid;
        let out = detach(py, |stop| {
            heights::with_heights(grid, min_agl, ceiling, stop)
        })?;
        Ok(Self::wrap(out))
    }

    /// Precomputes the jumps of JPS+ for one corner rule and keeps them with the grid.
    ///
    /// For every free cell and each of the eight directions, the distance to the next jump
    /// point or to the wall (Harabor & Grastien, ICAPS 2014, "Improving Jump Point Search"),
    /// 17 bytes per cell. From then on `shortest_path` on this grid, with that corner rule,
    /// runs JPS+ on the table (its result's `algorithm` is "jps+") unless `radius` or the
    /// options leave jump-point search (costs, several goals, fewer neighbours). The grid's
    /// cells never change, so the table never goes stale: grids derived from this one
    /// (`inflate`, `with_heights`, the inflation of `radius=`) have their own cells and no
    /// table. Built once per rule: a later call returns the same report without rebuilding.
    /// The interpreter is released meanwhile and Ctrl-C interrupts it.
    ///
    /// Parameters
    /// ----------
    /// corner_cutting : bool, optional
    ///     The corner rule the table serves, as `shortest_path`'s (default False, the MovingAI
    ///     rule); call once with each to serve both.
    ///
    /// Returns
    /// -------
    /// JumpTable
    ///     The rule, the build time and the bytes held.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     If `corner_cutting` is not a bool.
    /// ValueError
    ///     If the grid is not 2D.
    /// MemoryError
    ///     If the table cannot be allocated.
    /// KeyboardInterrupt
    ///     On Ctrl-C.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> import uavplan
    /// >>> g = uavplan.OccupancyGrid(np.zeros((30, 20), dtype=bool))
    /// >>> t = g.precompute_jumps()
    /// >>> t.corner_cutting, t.bytes >= 32 * 22 * 17
    /// (False, True)
    /// >>> uavplan.shortest_path(g, (0, 0), (29, 5)).algorithm
    /// 'jps+'
    #[pyo3(signature = (*, corner_cutting=false))]
    fn precompute_jumps(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
    ) -> PyResult<PyJumpTable> {
        let grid = &*self.grid;
        let t = detach(py, |stop| grid.precompute_jumps(corner_cutting, stop))?;
        Ok(PyJumpTable {
            corner_cutting: t.corner_cutting(),
            build_s: t.build_s(),
            bytes: t.bytes(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "OccupancyGrid(shape={:?}, blocked={})",
            self.grid.shape(),
            self.grid.blocked_count()
        )
    }
}

/// What `OccupancyGrid.precompute_jumps` built: the JPS+ jump table of a grid for one corner
/// rule, kept with the grid.
///
/// Attributes
/// ----------
/// corner_cutting : bool
///     The corner rule it serves.
/// build_s : float
///     Seconds the build took (the first call's).
/// bytes : int
///     Bytes it holds.
///
/// Examples
/// --------
/// >>> import uavplan
/// >>> uavplan.OccupancyGrid([[0, 0], [0, 1]]).precompute_jumps(corner_cutting=True).corner_cutting
/// True
#[pyclass(name = "JumpTable", module = "uavplan", frozen)]
pub struct PyJumpTable {
    #[pyo3(get)]
    corner_cutting: bool,
    #[pyo3(get)]
    build_s: f64,
    #[pyo3(get)]
    bytes: usize,
}

#[pymethods]
impl PyJumpTable {
    fn __repr__(&self) -> String {
        format!(
            "JumpTable(corner_cutting={}, build_s={:.6}, bytes={})",
            if self.corner_cutting { "True" } else { "False" },
            self.build_s,
            self.bytes
        )
    }
}
