//! The one error type of the core. The binding layer maps each variant to one Python exception.
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// A value is of the right kind but not acceptable (maps to `ValueError`).
    #[error("{0}")]
    InvalidArgument(String),
    /// A coordinate lies outside the grid (maps to `IndexError`).
    #[error("{0}")]
    OutOfBounds(String),
    /// A large buffer could not be allocated; names it and its size (maps to `MemoryError`).
    #[error("out of memory: {0}")]
    OutOfMemory(Allocation),
    /// The caller's `Interrupt` asked to stop (maps to the poll's error, `KeyboardInterrupt`).
    #[error("interrupted")]
    Interrupted,
}

pub type Result<T> = std::result::Result<T, CoreError>;

/// What could not be allocated. It is put into words only when shown: a failed allocation
/// happens at the cap of the address space, while the search still holds its other buffers,
/// and building a message there could itself fail (an abort, seen under RLIMIT_AS).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Allocation {
    pub what: &'static str,
    pub items: usize,
    pub item_bytes: usize,
}

impl std::fmt::Display for Allocation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Allocation {
            what,
            items,
            item_bytes,
        } = *self;
        match items.checked_mul(item_bytes) {
            Some(b) => write!(f, "{what}: cannot allocate {b} bytes ({items} items)"),
            None => write!(f, "{what}: {items} items exceed the address space"),
        }
    }
}

/// Shorthand for an `InvalidArgument` error built with `format!`.
#[macro_export]
macro_rules! invalid {
    ($($arg:tt)*) => { $crate::error::CoreError::InvalidArgument(format!($($arg)*)) };
}

/// Checks that `value` (named `what`) is a finite number > 0.
pub(crate) fn positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid!("{what}: must be a finite number > 0, got {value}"))
    }
}
