//! Test doubles: robots simple enough that the analytic answer is known (the point-mass
//! linear inverted pendulum).

pub mod lipm_double;
