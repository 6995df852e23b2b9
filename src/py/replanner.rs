//! `uavplan._core.Replanner`: D* Lite's search state kept between calls (issue 22); every
//! repair runs with the interpreter released and Ctrl-C able to stop it.
use super::convert::{cell, named};
use super::cost_grid::Target;
use super::grid::PyOccupancyGrid;
use super::interrupt::detach;
use super::search::{connectivity, outcome};
use crate::search::{DStarLite, ReplanOptions};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::Arc;

/// The replanner's state: the map as it is now and the search repaired at each plan.
#[pyclass(name = "Replanner", module = "uavplan._core")]
pub struct PyReplanner {
    core: DStarLite,
    /// The true obstacles as last handed out, until the next update.
    walls: Option<Py<PyOccupancyGrid>>,
}

#[pymethods]
impl PyReplanner {
    #[new]
    #[pyo3(signature = (grid, start, goal, *, connectivity=None, corner_cutting=false, radius=0.0))]
    fn new(
        py: Python<'_>,
        grid: &Bound<'_, PyAny>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        connectivity: Option<Bound<'_, PyAny>>,
        #[pyo3(from_py_with = named::corner_cutting)] corner_cutting: bool,
        #[pyo3(from_py_with = named::radius)] radius: f64,
    ) -> PyResult<Self> {
        let target = Target::coerce(grid)?;
        let (s, g) = (cell("start", start)?, cell("goal", goal)?);
        let ndim = target.parts().0.ndim();
        let options = ReplanOptions {
            connectivity: self::connectivity(connectivity.as_ref(), ndim)?,
            corner_cutting,
            radius,
        };
        let core = detach(py, |stop| match &target {
            Target::Occupancy(o) => DStarLite::new(&o.get().grid, &s, &g, &options, stop),
            Target::Costs(c) => {
                let c = c.get();
                DStarLite::with_costs(&c.grid, c.model, &s, &g, &options, stop)
            }
        })?;
        Ok(Self { core, walls: None })
    }

    /// (search outcome as `search` returns it, the blocked end "start"/"goal" or None)
    fn plan<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let core = &mut self.core;
        let (out, blocked_end) = detach(py, |stop| core.plan(stop))?;
        (outcome(py, out, self.core.ndim())?, blocked_end).into_pyobject(py)
    }

    /// Changes the cells of an (k, d) int64 array to the (k,) float64 values.
    fn update(
        &mut self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        values: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let d = cells.shape()[1];
        if d != self.core.ndim() {
            return Err(PyValueError::new_err(format!(
                "cells: expected an (k, {}) array of cells, got shape {:?}",
                self.core.ndim(),
                cells.shape()
            )));
        }
        let rows: Vec<Vec<i64>> = cells
            .as_array()
            .rows()
            .into_iter()
            .map(|r| r.to_vec())
            .collect();
        let values = values.as_array().to_vec();
        self.walls = None;
        let core = &mut self.core;
        detach(py, |stop| core.update(&rows, &values, stop))
    }

    fn move_to(&mut self, cell: &Bound<'_, PyAny>) -> PyResult<()> {
        Ok(self.core.move_to(&super::convert::cell("cell", cell)?)?)
    }

    fn set_goal(&mut self, py: Python<'_>, cell: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = super::convert::cell("cell", cell)?;
        let core = &mut self.core;
        detach(py, |_| core.set_goal(&p))
    }

    /// (last_expanded, last_elapsed_s, total_expanded, total_elapsed_s, plans)
    #[getter]
    fn stats(&self) -> (u64, f64, u64, f64, u64) {
        let s = self.core.stats();
        (
            s.last_expanded,
            s.last_elapsed_s,
            s.total_expanded,
            s.total_elapsed_s,
            s.plans,
        )
    }

    /// (start, goal) cells.
    #[getter]
    fn ends(&self) -> (Vec<usize>, Vec<usize>) {
        let (s, g) = self.core.ends();
        let d = self.core.ndim();
        (s[..d].to_vec(), g[..d].to_vec())
    }

    /// The true obstacles now, an OccupancyGrid kept until the next update.
    #[getter]
    fn occupancy(&mut self, py: Python<'_>) -> PyResult<Py<PyOccupancyGrid>> {
        if let Some(w) = &self.walls {
            return Ok(w.clone_ref(py));
        }
        let core = &self.core;
        let walls = detach(py, |_| core.walls())?;
        let w = Py::new(py, PyOccupancyGrid::shared(Arc::new(walls)))?;
        self.walls = Some(w.clone_ref(py));
        Ok(w)
    }
}
