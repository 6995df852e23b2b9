//! Method 2's local planner: artificial potential fields (traditional and improved, with
//! analytic forces). The static obstacles' distance they read is the grid's
//! (`grid::ObstacleDistance`); the simulator that flies with them is `fusion`.
pub mod potential;

pub use potential::{FieldKind, FieldParams, FieldSample};
