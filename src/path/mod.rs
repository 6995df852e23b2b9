//! Path-to-path post-processing and the metrics the paper reports.
pub mod metrics;
pub mod prune_floyd;
