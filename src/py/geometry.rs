//! Bindings of the geometric queries: line of sight, clearance, path metrics, distance transform.
use super::convert::{cell, named, path_points, point};
use super::grid::PyOccupancyGrid;
use super::interrupt::detach;
use crate::grid::{
    clearance::{capped_path_clearance, path_clearance},
    distance,
    line_of_sight::check_point,
};
use crate::path::metrics;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

#[pyfunction]
#[pyo3(signature = (grid, a, b, corner_cutting=false))]
pub fn line_of_sight(
    grid: &Bound<'_, PyAny>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
) -> PyResult<bool> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &g.get().grid;
    let pa = check_point(g, "a", &point("a", a)?)?;
    let pb = check_point(g, "b", &point("b", b)?)?;
    Ok(crate::grid::line_of_sight(g, pa, pb, corner_cutting))
}

/// Exact distance of an (N, d) path to the blocked squares (cubes) and the grid's outside; with
/// `cap`, that distance or `cap` if it is farther (the cheap test "clearance >= cap").
#[pyfunction]
#[pyo3(signature = (grid, path, cap=None))]
pub fn clearance(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    path: &Bound<'_, PyAny>,
    cap: Option<f64>,
) -> PyResult<f64> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let pts = super::path::points("path", path, g)?;
    match cap {
        Some(c) if c.is_nan() || c < 0.0 => Err(PyValueError::new_err(format!(
            "cap: must be a number >= 0 (cells) or None, got {c}"
        ))),
        Some(c) if c.is_finite() => detach(py, |stop| capped_path_clearance(g, &pts, c, stop)),
        _ => detach(py, |stop| path_clearance(g, &pts, stop)),
    }
}

/// The free cell nearest `cell` whose centre keeps `radius` (see `grid::nearest_free`), as a
/// tuple of ints, or None when no cell of the grid does.
#[pyfunction]
#[pyo3(signature = (grid, cell, radius=0.0))]
pub fn nearest_free(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = named_cell)] cell: Vec<i64>,
    #[pyo3(from_py_with = named::radius)] radius: f64,
) -> PyResult<Option<Vec<usize>>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let found = detach(py, |stop| {
        crate::grid::nearest_free::nearest_free(g, &cell, radius, stop)
    })?;
    Ok(found.map(|p| p[..g.ndim()].to_vec()))
}

/// The widest way's bottleneck from free `start` to free `goal` (see
/// `search::bottleneck`): (clearance capped at `cap`, cell), or None when no way exists.
#[pyfunction]
pub fn widest_bottleneck(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    cap: f64,
) -> PyResult<Option<(f64, Vec<usize>)>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let (s, t) = (cell("start", start)?, cell("goal", goal)?);
    if !(cap > 0.0 && cap.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "cap: must be a finite number > 0 (cells), got {cap}"
        )));
    }
    let (s, t) = (g.free_cell("start", &s)?, g.free_cell("goal", &t)?);
    let found = detach(py, |stop| {
        crate::search::bottleneck::widest_bottleneck(g, s, t, cap, stop)
    })?;
    Ok(found.map(|b| (b.clearance, b.cell[..g.ndim()].to_vec())))
}

fn named_cell(obj: &Bound<'_, PyAny>) -> PyResult<Vec<i64>> {
    cell("cell", obj)
}

#[pyfunction]
pub fn path_length(path: PyReadonlyArray2<'_, f64>) -> PyResult<f64> {
    Ok(metrics::path_length(&path_points("path", &path)?.0))
}

#[pyfunction]
pub fn turning_angle(path: PyReadonlyArray2<'_, f64>) -> PyResult<f64> {
    Ok(metrics::turning_angle_deg(&path_points("path", &path)?.0))
}

/// Squared Euclidean distance from every cell to the nearest blocked cell, shaped like the grid.
#[pyfunction]
pub fn squared_distance_to_obstacles<'py>(
    py: Python<'py>,
    grid: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let grid = &*g.get().grid;
    let d = detach(py, |stop| {
        distance::squared_distance_to_obstacles(grid, stop)
    })?;
    Ok(PyArray1::from_vec(py, d)
        .reshape(g.get().grid.shape().to_vec())?
        .into_any())
}
