//! The planners' one status vocabulary, and what ended a run of the budgeted stochastic
//! planners (RRT, ACO), so that a seeded result says whether the machine's speed shaped it.
use crate::error::Result;
use crate::invalid;

/// How a search ended: "found", "no_path" (the search space is exhausted), or
/// "budget_exhausted" (a count budget or a time limit ran out first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchStatus {
    Found,
    NoPath,
    BudgetExhausted,
}

impl SearchStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            SearchStatus::Found => "found",
            SearchStatus::NoPath => "no_path",
            SearchStatus::BudgetExhausted => "budget_exhausted",
        }
    }
}

/// What ended a budgeted run. Only `TimeLimit` depends on the machine: a run ended by `Goal`
/// or `Budget` is the same for the same seed everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The planner stops at its first solution (RRT) and found one.
    Goal,
    /// The count budget (samples, iterations) was spent.
    Budget,
    /// The optional wall-clock limit ran out first.
    TimeLimit,
}

impl StopReason {
    /// "goal", "budget" or "time_limit".
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::Goal => "goal",
            StopReason::Budget => "budget",
            StopReason::TimeLimit => "time_limit",
        }
    }
}

/// Checks an optional wall-clock limit named `time_limit_s`: `None` or a finite number > 0.
pub fn check_time_limit(limit: Option<f64>) -> Result<()> {
    match limit {
        Some(t) if !(t.is_finite() && t > 0.0) => Err(invalid!(
            "time_limit_s: must be None or a finite number of seconds > 0, got {t}"
        )),
        _ => Ok(()),
    }
}
