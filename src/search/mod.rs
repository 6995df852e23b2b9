//! The one A* search and its options: heuristics, the paper's weightings and neighbourhoods.
mod astar;
pub mod heuristic;
pub mod neighborhood;
mod open_list;
pub mod weighting;
mod workspace;

pub use astar::{astar, astar_many, SearchOptions, SearchOutcome, SearchStatus};
pub use heuristic::Heuristic;
pub use neighborhood::Neighborhood;
pub use weighting::Weighting;
pub use workspace::{Workspace, WorkspacePool};
