//! Bindings of the corridor and the minimum-snap trajectory (`uavplan.trajectory` wraps these).
use super::convert::{path_points, rows_array};
use super::flight::{limits, violations, LimitTuple};
use super::grid::PyOccupancyGrid;
use super::interrupt::detach;
use crate::flight::corridor as core_corridor;
use crate::flight::min_snap::{self as core_min_snap, Keep, Order};
use crate::grid::line_of_sight::check_point;
use crate::grid::OccupancyGrid;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The points of `path` checked against the grid: its dimension and extent.
fn grid_points(grid: &OccupancyGrid, path: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    let (pts, d) = path_points("path", path)?;
    for (k, p) in pts.iter().enumerate() {
        check_point(grid, &format!("path: point {k}"), &p[..d])?;
    }
    Ok(pts)
}

/// The corridor of an (N, d) path in cells: (waypoints (K+1, d), lower (K, d), upper (K, d),
/// segment of each box).
#[pyfunction]
#[pyo3(signature = (grid, path, radius))]
pub fn corridor<'py>(
    py: Python<'py>,
    grid: &Bound<'py, PyAny>,
    path: PyReadonlyArray2<'py, f64>,
    radius: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let g = PyOccupancyGrid::coerce(grid)?;
    let g = &*g.get().grid;
    let pts = grid_points(g, &path)?;
    let nd = g.ndim();
    let c = detach(py, |stop| core_corridor::corridor(g, &pts, radius, stop))?;
    let (lower, upper): (Vec<[f64; 3]>, Vec<[f64; 3]>) =
        c.boxes.iter().map(|b| b.region(radius, nd)).unzip();
    (
        rows_array(py, &c.waypoints, nd)?,
        rows_array(py, &lower, nd)?,
        rows_array(py, &upper, nd)?,
        c.segment,
    )
        .into_pyobject(py)
}

/// The minimum-`order` trajectory through an (N, d) path in cells, in metres (`scale` per
/// axis): (durations, coefficients (M, c, 3), waypoints (M+1, d), segment, lower (M, d) and
/// upper (M, d) regions (NaN without a box), certified, failures [(piece, kind, time, value,
/// bound)], violations [(index, limit, value, bound)], length).
#[pyfunction]
#[pyo3(signature = (path, vehicle, scale, order, durations=None, grid=None, radius=0.0))]
#[allow(clippy::too_many_arguments)]
pub fn min_snap<'py>(
    py: Python<'py>,
    path: PyReadonlyArray2<'py, f64>,
    vehicle: LimitTuple,
    scale: [f64; 3],
    order: &str,
    durations: Option<PyReadonlyArray1<'py, f64>>,
    grid: Option<&Bound<'py, PyAny>>,
    radius: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let order = Order::parse(order)?;
    let lim = limits(vehicle);
    let durations: Option<Vec<f64>> = durations.map(|d| d.as_array().to_vec());
    let g = grid.map(PyOccupancyGrid::coerce).transpose()?;
    let g = g.as_ref().map(|g| &*g.get().grid);
    let (pts, nd) = match g {
        Some(g) => (grid_points(g, &path)?, g.ndim()),
        None => path_points("path", &path)?,
    };
    let keep = g.map(|grid| Keep { grid, radius });
    let tr = detach(py, |stop| {
        core_min_snap::min_snap(
            &pts,
            nd,
            scale,
            &lim,
            order,
            durations.as_deref(),
            keep.as_ref(),
            stop,
        )
    })?;
    let m = tr.durations.len();
    let c = order.coefficients();
    let none = [f64::NAN; 3];
    let (lower, upper): (Vec<[f64; 3]>, Vec<[f64; 3]>) =
        tr.regions.iter().map(|r| r.unwrap_or((none, none))).unzip();
    let coefficients = rows_array(py, &tr.coefficients, 3)?
        .cast_into::<numpy::PyArray2<f64>>()?
        .reshape([m, c, 3])?;
    let failures: Vec<(usize, &'static str, f64, f64, f64)> = tr
        .failures
        .iter()
        .map(|f| (f.piece, f.kind.name(), f.time, f.value, f.bound))
        .collect();
    (
        PyArray1::from_vec(py, tr.durations),
        coefficients,
        rows_array(py, &tr.waypoints, nd)?,
        tr.segment,
        rows_array(py, &lower, nd)?,
        rows_array(py, &upper, nd)?,
        tr.certified,
        failures,
        violations(&tr.violations),
        tr.length,
    )
        .into_pyobject(py)
}
