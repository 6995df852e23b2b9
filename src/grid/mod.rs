//! Occupancy storage and the questions a grid answers: is this cell free, is this segment free,
//! how far is the nearest obstacle, how many obstacles lie in a rectangle.
pub mod distance;
pub mod line_of_sight;
pub mod obstacle_count;
mod occupancy;
pub mod terrain;

pub use line_of_sight::line_of_sight;
pub use occupancy::OccupancyGrid;
