//! # upright-plugins
//!
//! The plugins of upright, by concept: attitude fusion ([`fusion`]), the
//! attitude-model instability indicator ([`attitude`]), the ZMP indicator and the
//! capture-point check ([`support`]), threshold and ground-truth baselines
//! ([`baselines`]) and the reflexes ([`reflexes`]). Each plugin registers itself with
//! the core registry. The point-mass test double `LipmDouble` lives in the
//! `upright-test-support` crate (`test-support/`).
//!
//! Every module is also reachable at the crate root (`upright_plugins::stop_walk`,
//! as before the grouping), so code written against 0.3.0 keeps compiling.

pub mod attitude;
pub mod baselines;
pub mod fusion;
pub mod reflexes;
pub mod support;

pub use attitude::{
    attitude_detector, attitude_error, attitude_indicator, attitude_learner, attitude_model,
    attitude_model_file, case_alignment, fourier_series, gait_period, instability_filter,
    speed_grid, symmetry,
};
pub use baselines::{capture_point_oracle, tilt_threshold};
pub use fusion::{attitude_fusion, complementary_filter};
/// The standstill detector's module under its former name.
#[deprecated(
    note = "renamed `standstill` (it holds the stop-walk reflex's standstill detector, not an instability indicator)"
)]
pub use reflexes::standstill as standstill_indicator;
pub use reflexes::{
    capture_step, capture_step_plan, slow_down, slow_down_profile, standstill, step_placement,
    stop_walk, stop_walk_profile,
};
pub use support::{
    capture_point, com_estimator, estimation_error, ground_frame, ground_support, margin_sigmoid,
    support_estimate, support_polygon, zmp,
};

pub use attitude_error::AttitudeError;
pub use attitude_fusion::{AttitudeFusion, AttitudeFusionConfig, AttitudeFusionSensor};
pub use attitude_indicator::{AttitudeIndicator, AttitudeIndicatorConfig};
pub use attitude_learner::{
    AttitudeLearner, LearnReport, LearnerConfig, PeriodOutcome, SteadyLimits,
};
pub use attitude_model::{AttitudeModel, SpeedModel};
pub use attitude_model_file::{default_model, default_model_text};
pub use speed_grid::SpeedGrid;
