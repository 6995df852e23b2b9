//! Bindings of the path post-processing: improved Floyd pruning and B-spline smoothing, with
//! `radius` (exact clearance of the continuous result; 0 = line of sight under the corner rule).
use super::convert::{named, path_points, rows_array, type_name};
use super::grid::PyOccupancyGrid;
use super::interrupt::detach;
use crate::grid::clearance::SegmentTest;
use crate::grid::OccupancyGrid;
use crate::path::prune_floyd as floyd;
use crate::smooth::{self, fillet::fillet as fillet_corners, BsplineOptions};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Improved Floyd pruning of an (N, d) float64 path; returns the (M, d) pruned path.
#[pyfunction]
#[pyo3(signature = (grid, path, corner_cutting=false, radius=0.0))]
pub fn prune_floyd<'py>(
    py: Python<'py>,
    grid: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
    #[pyo3(from_py_with = named::radius)] radius: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let pts = points("path", path, g)?;
    let test = SegmentTest::new(radius, corner_cutting)?;
    let out = detach(py, |stop| floyd::prune_floyd_with(g, &pts, test, stop))?;
    rows_array(py, &out, g.ndim())
}

/// Cubic B-spline smoothing of (N, d) float64 waypoints. Returns (points, control_points,
/// collision_free, repairs, fallback, length, max_curvature, max_chord_deviation).
#[pyfunction]
#[pyo3(signature = (grid, waypoints, samples_per_segment=20, corner_cutting=false,
    radius=0.0, max_repairs=50))]
pub fn bspline<'py>(
    py: Python<'py>,
    grid: &Bound<'py, PyAny>,
    waypoints: &Bound<'py, PyAny>,
    samples_per_segment: i64,
    #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
    #[pyo3(from_py_with = named::radius)] radius: f64,
    max_repairs: i64,
) -> PyResult<Bound<'py, PyTuple>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let pts = points("waypoints", waypoints, g)?;
    let samples_per_segment = usize::try_from(samples_per_segment)
        .ok()
        .filter(|&s| s > 0)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "samples_per_segment: must be a positive integer, got {samples_per_segment}"
            ))
        })?;
    let max_repairs = usize::try_from(max_repairs).map_err(|_| {
        PyValueError::new_err(format!(
            "max_repairs: must be an integer >= 0, got {max_repairs}"
        ))
    })?;
    let opts = BsplineOptions {
        samples_per_segment,
        corner_cutting,
        max_repairs,
        radius,
    };
    let s = detach(py, |stop| smooth::bspline(g, &pts, &opts, stop))?;
    let d = g.ndim();
    (
        rows_array(py, &s.points, d)?,
        rows_array(py, &s.control_points, d)?,
        s.collision_free,
        s.repairs,
        s.fallback,
        s.length,
        s.max_curvature,
        s.max_chord_deviation,
    )
        .into_pyobject(py)
}

/// Corner fillets of curvature `max_curvature` on (N, d) float64 waypoints. Returns (points,
/// collision_free, fallback, length, max_curvature, reason or None, the pieces' rational
/// quadratic control points (P, 3, d), their weights [(1, w, 1)]).
#[pyfunction]
#[pyo3(signature = (grid, waypoints, max_curvature, corner_cutting=false, radius=0.0))]
pub fn fillet<'py>(
    py: Python<'py>,
    grid: &Bound<'py, PyAny>,
    waypoints: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = named::max_curvature)] max_curvature: f64,
    #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
    #[pyo3(from_py_with = named::radius)] radius: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let pts = points("waypoints", waypoints, g)?;
    let test = SegmentTest::new(radius, corner_cutting)?;
    let f = detach(py, |stop| {
        fillet_corners(g, &pts, max_curvature, test, stop)
    })?;
    (
        rows_array(py, &f.points, g.ndim())?,
        f.collision_free,
        f.fallback,
        f.length,
        f.max_curvature,
        f.reason,
        PyArray1::from_vec(
            py,
            f.pieces
                .iter()
                .flat_map(|(c, _)| c.iter().flat_map(|q| q[..g.ndim()].to_vec()))
                .collect(),
        )
        .reshape([f.pieces.len(), 3, g.ndim()])?,
        f.pieces
            .iter()
            .map(|&(_, w)| [1.0, w, 1.0])
            .collect::<Vec<[f64; 3]>>(),
    )
        .into_pyobject(py)
}

/// The points of an (N, d) float64 array argument `what`, with d the grid's dimension. Range
/// and finiteness are checked by the core.
pub(super) fn points(
    what: &str,
    obj: &Bound<'_, PyAny>,
    grid: &OccupancyGrid,
) -> PyResult<Vec<[f64; 3]>> {
    let nd = grid.ndim();
    let arr: PyReadonlyArray2<'_, f64> = obj.extract().map_err(|_| {
        let shape = obj
            .getattr("shape")
            .and_then(|s| s.repr())
            .map(|r| format!(" of shape {r}"))
            .unwrap_or_default();
        let dtype = obj
            .getattr("dtype")
            .and_then(|s| s.str())
            .map(|r| format!(" with dtype {r}"))
            .unwrap_or_default();
        PyTypeError::new_err(format!(
            "{what}: expected an (N, {nd}) float64 NumPy array, got {}{shape}{dtype}",
            type_name(obj)
        ))
    })?;
    let (pts, d) = path_points(what, &arr)?;
    if d != nd {
        return Err(PyValueError::new_err(format!(
            "{what}: has {d} coordinates per point but the grid is {nd}D; expected an (N, {nd}) array"
        )));
    }
    Ok(pts)
}
