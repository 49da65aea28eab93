//! What upright's tests share, in one place instead of the libraries and copies in
//! each test file (not published, a dev-dependency only):
//!
//! - [`lipm_double`]: `LipmDouble`, a walking robot whose centre of mass follows the
//!   linear inverted pendulum exactly, for the support-polygon, ZMP, capture-point and
//!   capture-step chain against a known answer;
//! - [`counting_alloc`]: a global allocator that counts the current thread's
//!   allocations, for the tests that per-tick paths do not allocate;
//! - [`cli`]: running the `upright` binary from an integration test;
//! - [`python`]: the Python interpreter of the tests against independent readers
//!   and writers (MCAP, ROS 2 bags).
//!
//! The physics-free `synthetic` robot is not here: it is a registered robot type
//! that scenarios and the examples use (`upright_core::synthetic_robot`).

pub mod cli;
pub mod counting_alloc;
pub mod lipm_double;
pub mod python;

pub use counting_alloc::{CountingAllocator, allocations};
pub use lipm_double::{LipmDouble, LipmKinematics, LipmParams};
pub use python::independent_python;
