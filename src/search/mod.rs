//! The one A* search and its options (heuristics, the paper's weightings and neighbourhoods,
//! cost grids), cost-to-go fields, and the status vocabulary every planner reports in.
mod anya;
mod astar;
pub mod bottleneck;
mod cost_to_go;
pub mod heuristic;
mod jps;
mod jps3d;
mod jps_plus;
mod jpsw;
pub mod neighborhood;
mod open_list;
pub mod radius;
mod shortest_path;
mod status;
mod theta_star;
pub mod weighting;
mod workspace;

pub use anya::{anya, AnyaOptions, AnyaOutcome};
pub use astar::{astar, astar_with, MoveCosts, SearchOptions, SearchOutcome};
pub use cost_to_go::{cost_to_go, FieldOptions};
pub use heuristic::Heuristic;
pub use jps::{jps, JumpOptions, JumpOutcome};
pub use jps3d::jps3d;
pub use jps_plus::{jps_plus, JumpTable};
pub use jpsw::jpsw;
pub use neighborhood::Neighborhood;
pub use radius::RadiusGrid;
pub use shortest_path::{shortest_path, Algorithm, PathOptions, ShortestPath};
pub use status::{check_time_limit, SearchStatus, StopReason};
pub use theta_star::{theta_star, ThetaOptions};
pub use weighting::Weighting;
pub use workspace::{Workspace, WorkspacePool};
