//! # upright-plugins
//!
//! The plugins of upright: attitude fusion, the attitude-model instability indicator,
//! the ZMP indicator, the capture-point check, threshold baselines, and the slow-down
//! and stop-walk reflexes. Each registers itself with the core registry.

pub mod tilt_threshold;
