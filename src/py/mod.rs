//! The binding layer, the only code that knows about Python: extract and validate arguments,
//! release the interpreter around the core, convert results into NumPy arrays.
mod anya;
mod convert;
mod cost_grid;
mod flight;
mod fusion;
mod geometry;
mod grid;
mod interrupt;
mod path;
mod search;
mod shortest_path;
mod terrain3d;
mod theta_star;

use crate::error::CoreError;
use pyo3::exceptions::{PyIndexError, PyKeyboardInterrupt, PyMemoryError, PyValueError};
use pyo3::prelude::*;

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        match e {
            CoreError::InvalidArgument(m) => PyValueError::new_err(m),
            CoreError::OutOfBounds(m) => PyIndexError::new_err(m),
            CoreError::OutOfMemory(_) => PyMemoryError::new_err(e.to_string()),
            CoreError::Interrupted => PyKeyboardInterrupt::new_err(e.to_string()),
        }
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<grid::PyOccupancyGrid>()?;
    m.add_class::<grid::PyJumpTable>()?;
    m.add_class::<cost_grid::PyCostGrid>()?;
    m.add_function(wrap_pyfunction!(search::cost_to_go, m)?)?;
    m.add_function(wrap_pyfunction!(search::search, m)?)?;
    m.add_function(wrap_pyfunction!(search::search_many, m)?)?;
    m.add_function(wrap_pyfunction!(shortest_path::shortest_path, m)?)?;
    m.add_function(wrap_pyfunction!(shortest_path::shortest_path_many, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::line_of_sight, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::clearance, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::nearest_free, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::widest_bottleneck, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::path_length, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::turning_angle, m)?)?;
    m.add_function(wrap_pyfunction!(
        geometry::squared_distance_to_obstacles,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(path::prune_floyd, m)?)?;
    m.add_function(wrap_pyfunction!(path::bspline, m)?)?;
    m.add_function(wrap_pyfunction!(path::fillet, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::paper_terrain, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::paper_terrain_surface, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::paper_terrain_points, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::rrt, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::aco, m)?)?;
    m.add_function(wrap_pyfunction!(terrain3d::bezier, m)?)?;
    m.add_function(wrap_pyfunction!(fusion::polyline_optimise, m)?)?;
    m.add_function(wrap_pyfunction!(fusion::apf_field, m)?)?;
    m.add_function(wrap_pyfunction!(fusion::fusion_run, m)?)?;
    m.add_function(wrap_pyfunction!(fusion::validate_fusion_config, m)?)?;
    m.add_function(wrap_pyfunction!(fusion::segment_clearances, m)?)?;
    m.add_function(wrap_pyfunction!(flight::time_parametrize, m)?)?;
    m.add_function(wrap_pyfunction!(flight::check_limits, m)?)?;
    m.add_function(wrap_pyfunction!(theta_star::theta_star, m)?)?;
    m.add_function(wrap_pyfunction!(anya::anya, m)?)?;
    Ok(())
}
