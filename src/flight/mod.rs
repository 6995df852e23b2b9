//! Flight: turning a path into a trajectory a vehicle can fly.
pub mod corridor;
pub mod curve;
pub mod min_snap;
pub mod speed_profile;

pub use curve::CurvePiece;
pub use speed_profile::{
    check, time_parametrize, time_parametrize_curve, LimitKind, Limits, Profile, Violation,
};
