//! Sampling-based planning: RRT and RRT* (the paper's RRT baseline, method 3).
pub mod rrt;

pub use rrt::{rrt, RrtOptions, RrtOutcome, RrtVariant};
