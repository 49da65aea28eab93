//! The support-based indicators (docs/method.md §4.3, §5): the centre of mass, the
//! support polygon and the ground frame as the robot estimates them, the
//! `capture_point` and `zmp` indicators, and how well they estimate.

pub mod capture_point;
pub mod com_estimator;
pub mod estimation_error;
pub mod ground_frame;
pub mod ground_support;
pub mod margin_sigmoid;
pub mod support_estimate;
pub mod support_polygon;
pub mod zmp;
