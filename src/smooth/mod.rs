//! Smoothing: waypoint polyline to flyable curve, collision-checked and repaired.
pub mod bezier;
pub mod bspline;
mod repair;

pub use bspline::{bspline, BsplineOptions, Smoothed};
