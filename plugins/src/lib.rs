//! # upright-plugins
//!
//! The plugins of upright: attitude fusion, the attitude-model instability indicator,
//! the ZMP indicator, the capture-point check, threshold baselines, and the slow-down
//! and stop-walk reflexes. Each registers itself with the core registry.

pub mod tilt_threshold;

pub mod attitude_detector;
#[cfg(test)]
mod attitude_end_to_end_tests;
pub mod attitude_error;
pub mod attitude_fusion;
pub mod attitude_indicator;
pub mod attitude_learner;
pub mod attitude_model;
pub mod attitude_model_file;
pub mod case_alignment;
pub mod complementary_filter;
pub mod fourier_series;
pub mod gait_period;
pub mod instability_filter;
pub mod speed_grid;
pub mod symmetry;

pub use attitude_error::AttitudeError;
pub use attitude_fusion::{AttitudeFusion, AttitudeFusionConfig, AttitudeFusionSensor};
pub use attitude_indicator::{AttitudeIndicator, AttitudeIndicatorConfig};
pub use attitude_learner::{
    AttitudeLearner, LearnReport, LearnerConfig, PeriodOutcome, SteadyLimits,
};
pub use attitude_model::{AttitudeModel, SpeedModel};
pub use attitude_model_file::{default_model, default_model_text};
pub use speed_grid::SpeedGrid;

pub mod capture_step;
pub mod capture_step_plan;
pub mod slow_down;
pub mod slow_down_profile;
pub mod standstill_indicator;
pub mod step_placement;
pub mod stop_walk;
pub mod stop_walk_profile;

pub mod capture_point;
pub mod capture_point_oracle;
pub mod com_estimator;
pub mod estimation_error;
pub mod ground_frame;
pub mod ground_support;
pub mod lipm_double;
pub mod margin_sigmoid;
pub mod support_estimate;
pub mod support_polygon;
pub mod zmp;
