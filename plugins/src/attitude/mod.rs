//! The paper's attitude model and its instability indicator (docs/method.md §3): the
//! model of the trunk's attitude over the gait phase, its learning from a gait test
//! sequence, the symmetry elimination, the detector and the `attitude` indicator
//! plugin.

pub mod attitude_detector;
#[cfg(test)]
mod attitude_end_to_end_tests;
pub mod attitude_error;
pub mod attitude_indicator;
pub mod attitude_learner;
pub mod attitude_model;
pub mod attitude_model_file;
pub mod case_alignment;
pub mod fourier_series;
pub mod gait_period;
pub mod instability_filter;
pub mod speed_grid;
pub mod symmetry;
