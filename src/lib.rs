//! # upright
//!
//! The command-line program and experiment runner of upright.
