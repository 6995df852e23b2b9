//! Method 2's local planner: artificial potential fields (traditional and improved, with
//! analytic forces), the static obstacles' distance field they read, and the fusion simulator
//! that flies a point UAV along the optimised global path among moving obstacles (Table 4).
pub mod fusion;
pub mod potential;

pub use fusion::{
    plan_global, simulate, FusionConfig, FusionOutcome, FusionStatus, GlobalPlan, Motion,
    MovingObstacle,
};
pub use potential::{FieldKind, FieldParams, FieldSample, ObstacleDistance};
