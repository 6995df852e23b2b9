//! uavplan core: occupancy grids, the A* search with the paper's f(n) options, path
//! post-processing and metrics. Nothing in here knows about Python except `py`, which is
//! compiled only with the "python" feature.
pub mod error;
pub mod field;
pub mod flight;
pub mod fusion;
pub mod grid;
pub mod interrupt;
pub mod memory;
pub mod path;
pub mod rng;
pub mod sampling;
pub mod search;
pub mod smooth;
pub mod swarm;

#[cfg(feature = "python")]
mod py;

pub use error::CoreError;
pub use interrupt::Interrupt;
