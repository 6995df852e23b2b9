//! Flight: turning a path into a trajectory a vehicle can fly.
pub mod corridor;
pub mod min_snap;
pub mod speed_profile;

pub use speed_profile::{check, time_parametrize, LimitKind, Limits, Profile, Violation};
