//! # upright-robots
//!
//! Robots for upright: the simulated Jupp KidSize humanoid on rapier3d and a robot
//! that replays a CSV log recorded on real hardware.
//!
//! ## Jupp (plugin `jupp`)
//!
//! - **Body** (`data/jupp.urdf`, primitive shapes, loaded with `rapier3d-urdf` as one
//!   multibody): 2.30 kg, about 0.59 m tall standing, 19 revolute joints (per leg hip
//!   yaw/roll/pitch, knee, ankle pitch/roll; per arm shoulder pitch/roll, elbow; a trunk
//!   pitch joint between trunk and pelvis). Soles 10 cm × 6 cm, friction 0.9. The trunk
//!   is the multibody root and carries the IMU. Self-contacts are off (legs may pass
//!   through each other); every link collides with the ground and walls.
//! - **Framework data** (`data/jupp.ron`): joint roles and order, servo gains and
//!   limits, IMU mount, push points, gait and IMU parameters. Both files are embedded;
//!   the plugin config may name other files relative to the scenario directory.
//! - **Servos** ([`servo`]): rapier `MotorModel::ForceBased` PD, legs 60 N·m/rad,
//!   0.6 N·m·s/rad, 4 N·m; arms 30, 0.3, 2 N·m; set points rate-limited to 7 rad/s;
//!   encoders 4096 counts/turn; torque estimate from the PD law.
//! - **Gait** ([`gait_engine`], [`leg_ik`]): Behnke's leg interface and motion
//!   primitives, closed-form leg IK, 1.75 Hz (3.5 steps/s), acceleration limits, 3 s
//!   start ramp, stop with a longer last step and crouch.
//! - **Sensors** ([`imu_model`], [`foot_sensors`]): dual-axis accelerometer and
//!   roll/pitch gyros with bandwidth, noise, bias, drift, range and quantisation; foot
//!   force sensors from contact impulses.
//! - **Physics**: dt 1 ms, 1 solver iteration, 8 internal PGS iterations, no default
//!   damping on the free root or the joints.
//!
//! ## Measured (2-core VM, shared; commands in the examples' docs)
//!
//! - All 60 support speeds (docs/method.md §3) walk 30 s from standstill, noise on
//!   (`cargo run -p upright-robots --release --example support_grid`: 60 of 60), and
//!   the 20-minute gait test sequence of [`test_sequence`] walks without a fall
//!   (`cargo test -p upright-robots --release --test walking -- --ignored`).
//! - Speed at full command, measured over 12 s of steady walking: 0.26 m/s forward,
//!   0.09 m/s sideways, 0.69 rad/s turning ([`GaitParams::max_speed`]); backward at
//!   command −0.3: −0.068 m/s. The map is monotonic on each axis
//!   (`commanded_speed_maps_monotonically_to_measured_speed`). Full backward command
//!   (−1) is outside the support grid and falls within 10 s.
//! - Trunk sway is periodic with the gait (`support_grid -- 30 7,22,24,27,37,52`):
//!   roll amplitude (half peak-to-peak per period, mean ± sd over periods) 2.95±0.05°
//!   at v = (−0.3, 0, 0), 3.12±0.03° standing in place, 3.08±0.08° at (0.25, 0, 0),
//!   2.96±0.07° at (0.5, 0, 0), 3.11±0.04° at (0, 0.25, 0), 2.98±0.11° at (0, 0, 1);
//!   pitch 0.85, 0.53, 1.33, 1.88, 0.67, 2.97°; the rms over the phase of the
//!   cycle-to-cycle standard deviation is 0.09–0.15° (roll) and 0.08–0.16° (pitch).
//! - Without reflexes, walking at command v_x = 0.5, 10 ms pushes, 20 per level over
//!   the gait phase, fall = tilt > 45° (or `fallen`) within 5 s (`push_curve -- walk
//!   0.1`, and `push_curve -- walk 0.025 trunk_front,trunk_rear,arm_front,arm_rear
//!   0.3` for the finer levels), falls out of 20:
//!
//!   | N·s | 0.30 | 0.325 | 0.35 | 0.375 | 0.40 | 0.425 | 0.45 | 0.475 | 0.50 | 0.525 | 0.55 | 0.575 | 0.60 | 0.70 |
//!   | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
//!   | trunk_front | 0 | 0 | 1 | 1 | 14 | 20 | 20 | | | | | | | |
//!   | trunk_rear | 0 | 0 | 0 | 0 | 1 | 2 | 7 | 17 | 20 | 20 | | | | |
//!   | arm_front | 0 | 0 | 1 | 1 | 2 | 11 | 17 | 19 | 19 | 20 | 20 | | | |
//!   | arm_rear | 0 | 0 | 1 | 1 | 0 | 3 | 6 | 9 | 16 | 17 | 18 | 20 | 19 | |
//!
//!   Sideways, at 0.1 N·s steps: trunk_left 0.2: 0, 0.3: 8, 0.4: 11, 0.5: 15, 0.6: 19,
//!   0.7: 20; trunk_right 0.1: 0, 0.2: 1, 0.3: 8, 0.4: 11, 0.5: 14, 0.6: 19, 0.7: 20.
//!   Falls develop slowly in the sagittal plane and fast sideways (`stop_probe`):
//!   trunk_front 0.4 N·s, median 2.56 s from push to fall (1.36–4.21 s); trunk_left
//!   0.4 N·s, median 0.74 s (0.64–2.36 s).
//!   Standing (gait stopped), the same pushes are deterministic (the standing robot
//!   does not change between push times): no fall up to, and 20/20 from,
//!   trunk_front 0.6, trunk_rear 0.5, trunk_left 0.7, trunk_right 0.7, arm_front 0.7,
//!   arm_rear 0.5 N·s (`push_curve -- stand 0.1`).
//! - Speed (`cargo bench -p upright-robots --bench jupp_step`): a 12 ms control tick
//!   of walking takes 1.54 ms (2026-12-15; 1.46 ms in an earlier run), 7.8 simulated
//!   seconds per wall second, 128 µs per 1 ms physics step, against 124.4 µs for
//!   rapier's `PhysicsPipeline::step` alone on the same bodies and joints (3% over).
//!   Cloning a snapshot takes 11 µs.
//! - rapier facts re-checked on this model: with `MotorModel::AccelerationBased` and
//!   the same gains the standing robot collapses within 2 s; leaving rapier's default
//!   0.1 damping on the free root's angular DOFs makes the walking robot survive the
//!   0.4 N·s front push 20/20 times instead of falling 14/20 (it is zeroed here); a
//!   force held for n physics steps with `add_force` delivers n·F·dt exactly
//!   (`push_delivers_exact_impulse`, within 0.3%); a clone with a fresh
//!   `PhysicsPipeline` continues bit-identically (`tests/snapshot.rs`).

pub mod error;
pub mod fk_pass;
pub mod foot_sensors;
pub mod gait_engine;
pub mod ground_truth;
pub mod imu_model;
pub mod jupp_description;
pub mod jupp_robot;
pub mod kinematics;
pub mod leg_ik;
pub mod physics_world;
pub mod push;
pub mod servo;

pub use error::RobotsError;
pub use gait_engine::{GaitEngine, GaitOutput, GaitParams, StepGeometry, StopParams};
pub use jupp_description::JuppDescription;
pub use jupp_robot::{JuppOptions, JuppRobot};
pub use kinematics::{HalfAngleTable, JuppKinematics, KinematicTree};
pub use leg_ik::{LegInterface, LegKinematics};
pub mod jupp_plugin;
pub mod test_sequence;
pub mod walk_stats;

pub mod csv_log;

pub use csv_log::{CsvLog, CsvLogConfig, CsvLogRobot};
