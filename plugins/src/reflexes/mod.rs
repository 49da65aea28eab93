//! The reflexes (docs/method.md §4): `slow_down`, `stop_walk` (with its standstill
//! indicator and step placement) and `capture_step`, each a plugin over a tested
//! profile or planner.

pub mod capture_step;
pub mod capture_step_plan;
pub mod slow_down;
pub mod slow_down_profile;
pub mod standstill;
pub mod step_placement;
pub mod stop_walk;
pub mod stop_walk_profile;
