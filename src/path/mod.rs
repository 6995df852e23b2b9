//! Path-to-path post-processing and the metrics the paper reports.
pub mod metrics;
pub mod polyline;
pub mod prune_floyd;
