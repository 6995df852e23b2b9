//! Ctrl-C for the core's long calls: the one way the bindings release the interpreter.
use crate::Interrupt;
use pyo3::prelude::*;
use std::sync::Mutex;

/// Runs `work` with the interpreter released and an `Interrupt` that polls Python's signal
/// handlers (`check_signals`, on this thread, every `interrupt::PERIOD` at most). When a
/// handler raises (Ctrl-C: `KeyboardInterrupt`) that error is returned and whatever `work`
/// computed is dropped; memory kept between calls (workspace pools) stays valid.
pub fn detach<T, E>(
    py: Python<'_>,
    work: impl FnOnce(&Interrupt) -> Result<T, E> + Send,
) -> PyResult<T>
where
    T: Send,
    E: Into<PyErr> + Send,
{
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let poll = || match Python::attach(|py| py.check_signals()) {
        Ok(()) => false,
        Err(e) => {
            if let Ok(mut slot) = raised.lock() {
                slot.get_or_insert(e);
            }
            true
        }
    };
    let out = py.detach(|| work(&Interrupt::new(&poll)));
    match raised.into_inner().ok().flatten() {
        Some(e) => Err(e),
        None => out.map_err(Into::into),
    }
}
