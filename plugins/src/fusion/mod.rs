//! Attitude estimation from the trunk's IMU: the `attitude_fusion` sensor plugin and
//! its complementary filter.

pub mod attitude_fusion;
pub mod complementary_filter;
