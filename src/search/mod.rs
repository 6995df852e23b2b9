//! The one A* search and its options (heuristics, the paper's weightings and neighbourhoods),
//! and the status vocabulary every planner reports in.
mod astar;
pub mod heuristic;
pub mod neighborhood;
mod open_list;
pub mod radius;
mod status;
pub mod weighting;
mod workspace;

pub use astar::{astar, SearchOptions, SearchOutcome};
pub use heuristic::Heuristic;
pub use neighborhood::Neighborhood;
pub use radius::RadiusGrid;
pub use status::{check_time_limit, SearchStatus, StopReason};
pub use weighting::Weighting;
pub use workspace::{Workspace, WorkspacePool};
