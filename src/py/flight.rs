//! Bindings of the speed profile and the limit check (`uavplan.flight` wraps these).
use super::convert::{path_points, rows_array};
use super::interrupt::detach;
use crate::flight::{self, CurvePiece, Limits, Profile, Violation};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The vehicle's limits as Python passes them: (max_speed, max_accel, max_climb_rate,
/// max_descent_rate, max_lateral_accel or None, min_turn_radius or None, min_speed).
pub(super) type LimitTuple = (f64, f64, f64, f64, Option<f64>, Option<f64>, f64);

pub(super) fn limits(l: LimitTuple) -> Limits {
    Limits {
        max_speed: l.0,
        max_accel: l.1,
        max_climb_rate: l.2,
        max_descent_rate: l.3,
        max_lateral_accel: l.4,
        min_turn_radius: l.5,
        min_speed: l.6,
    }
}

pub(super) fn violations(v: &[Violation]) -> Vec<(usize, &'static str, f64, f64)> {
    v.iter()
        .map(|v| (v.index, v.kind.name(), v.value, v.bound))
        .collect()
}

/// The fastest profile along an (N, 2|3) path in metres, resampled every `max_step` metres
/// (None: a twentieth of the braking distance): (t, position (M, 3), speed, velocity (M, 3),
/// acceleration (M, 3), length, violations [(index, limit, value, bound)]).
#[pyfunction]
#[pyo3(signature = (path, vehicle, start_speed, end_speed, max_step))]
pub fn time_parametrize<'py>(
    py: Python<'py>,
    path: PyReadonlyArray2<'py, f64>,
    vehicle: LimitTuple,
    start_speed: f64,
    end_speed: f64,
    max_step: Option<f64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let (pts, _) = path_points("path", &path)?;
    let lim = limits(vehicle);
    let p = detach(py, |stop| {
        flight::time_parametrize(&pts, &lim, start_speed, end_speed, max_step, stop)
    })?;
    profile(py, p)
}

/// The profile as Python receives it.
fn profile<'py>(py: Python<'py>, p: Profile) -> PyResult<Bound<'py, PyTuple>> {
    (
        PyArray1::from_vec(py, p.t),
        rows_array(py, &p.position, 3)?,
        PyArray1::from_vec(py, p.speed),
        rows_array(py, &p.velocity, 3)?,
        rows_array(py, &p.acceleration, 3)?,
        p.length,
        violations(&p.violations),
    )
        .into_pyobject(py)
}

/// The fastest profile along a curve of rational Bezier pieces in metres: `controls`
/// (P, degree + 1, 3) and `weights` (P, degree + 1); returns as [`time_parametrize`].
#[pyfunction]
#[pyo3(signature = (controls, weights, vehicle, start_speed, end_speed, max_step))]
pub fn time_parametrize_curve<'py>(
    py: Python<'py>,
    controls: PyReadonlyArray3<'py, f64>,
    weights: PyReadonlyArray2<'py, f64>,
    vehicle: LimitTuple,
    start_speed: f64,
    end_speed: f64,
    max_step: Option<f64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let (c, w) = (controls.as_array(), weights.as_array());
    let (count, points, dims) = c.dim();
    if dims != 3 || points < 2 || w.dim() != (count, points) {
        return Err(PyValueError::new_err(format!(
            "path: curve controls must be (P, degree + 1 >= 2, 3) with weights (P, degree + 1), got {:?} and {:?}",
            c.shape(),
            w.shape()
        )));
    }
    let pieces: Vec<CurvePiece> = (0..count)
        .map(|k| CurvePiece {
            control: (0..points)
                .map(|i| [c[[k, i, 0]], c[[k, i, 1]], c[[k, i, 2]]])
                .collect(),
            weights: (0..points).map(|i| w[[k, i]]).collect(),
        })
        .collect();
    let lim = limits(vehicle);
    let p = detach(py, |stop| {
        flight::time_parametrize_curve(&pieces, &lim, start_speed, end_speed, max_step, stop)
    })?;
    profile(py, p)
}

/// The limits an (N, 2|3) path in metres breaks, flown at times `t` (or only the geometric
/// ones without `t`): [(index, limit, value, bound)].
#[pyfunction]
#[pyo3(signature = (path, vehicle, t=None))]
pub fn check_limits(
    py: Python<'_>,
    path: PyReadonlyArray2<'_, f64>,
    vehicle: LimitTuple,
    t: Option<PyReadonlyArray1<'_, f64>>,
) -> PyResult<Vec<(usize, &'static str, f64, f64)>> {
    let (pts, _) = path_points("path", &path)?;
    let times: Option<Vec<f64>> = t.map(|t| t.as_array().to_vec());
    let lim = limits(vehicle);
    let v = detach(py, |_| flight::check(&pts, times.as_deref(), &lim))?;
    Ok(violations(&v))
}
