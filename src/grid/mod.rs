//! Occupancy storage and the questions a grid answers: is this cell free, is this segment free,
//! how far is the nearest obstacle, how many obstacles lie in a rectangle.
pub mod bit_rows;
pub mod clearance;
pub mod cost;
pub mod distance;
pub mod heights;
pub mod line_of_sight;
pub mod nearest_free;
pub mod obstacle_count;
mod obstacle_distance;
mod occupancy;
pub mod terrain;
#[cfg(test)]
pub(crate) mod test_grids;
pub mod uniform;

pub use cost::{Connectivity, CostGrid, CostModel};
pub use line_of_sight::line_of_sight;
pub use obstacle_distance::{ObstacleDistance, Point};
pub use occupancy::OccupancyGrid;
