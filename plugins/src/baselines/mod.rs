//! Baselines to compare the method with: the `tilt_threshold` indicator and the ground-
//! truth `capture_point_oracle`.

pub mod capture_point_oracle;
pub mod tilt_threshold;
