//! Swarm-intelligence planners: ant colony optimisation on the grid graph (the paper's ACO
//! baseline, method 3).
pub mod aco;

pub use aco::{aco, AcoOptions, AcoOutcome, Visibility};
