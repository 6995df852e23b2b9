//! Smoothing: waypoint polyline to flyable curve, collision-checked and repaired.
pub mod bezier;
pub mod bspline;
pub mod curvature;
pub mod fillet;
mod repair;

pub use bspline::{bspline, BsplineOptions, Smoothed};
