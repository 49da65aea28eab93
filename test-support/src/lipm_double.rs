//! `LipmDouble`: a walking robot double whose centre of mass follows the linear
//! inverted pendulum exactly, for testing the support-polygon, ZMP and capture-point
//! chain end to end against a known ground truth (not registered as a plugin).
//!
//! The CoM moves at constant height `h` with `c̈ = ω²(c − p)`, ω = sqrt(g/h), the CoP
//! `p` at the centre of the stance sole. Steps of fixed duration alternate the stance
//! foot; each new foot is placed from the capture point at touchdown (a DCM stepping
//! controller), so the double walks steadily at the commanded speed and turn rate and
//! recovers from pushes by stepping, up to a step-length limit beyond which it falls.
//! The trunk sways in roll, pitch and yaw with the gait, and the CoM moves relative
//! to the trunk, so the estimators see rotated, moving frames.
//!
//! Its "joint angles" are an encoding of the kinematics, not angles: `q[0..3]` the CoM
//! in the trunk frame, `q[3..9]` and `q[9..15]` the left and right sole poses in the
//! trunk frame (x, y, z, roll, pitch, yaw). [`LipmKinematics`] decodes them. The IMU
//! (at the trunk origin) reads the trunk's true specific force, optionally with
//! Gaussian noise; the foot sensors read the stance sole's load at its centre. A push
//! is a horizontal force on the CoM held for the push's duration.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;
use upright_core::angle::wrap_angle;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use upright_core::{
    Disturbance, FootForceReading, GaitReading, GroundTruth, ImuReading, Kinematics, MotionCommand,
    RawReadings, Robot, RobotError, RobotInfo, SoleGeometry, StepLimits,
};

use upright_plugins::support_polygon::{SupportPolygon, sole_part_below};

/// Parameters of the double.
#[derive(Clone, Debug, PartialEq)]
pub struct LipmParams {
    /// Mass, kg (default 2.3).
    pub mass: f64,
    /// CoM height, m (default 0.25).
    pub com_height: f64,
    /// Trunk origin above the CoM, m (default 0.08).
    pub trunk_above_com: f64,
    /// Step duration, s (default 0.25: 2 gait periods per second).
    pub step_time: f64,
    /// Lateral distance of each foot from the walking line, m (default 0.05).
    pub foot_offset: f64,
    /// Forward speed at command 1, m/s (default 0.3).
    pub max_speed: f64,
    /// Turn rate at command 1, rad/s (default 0.6).
    pub max_turn: f64,
    /// Longest step the controller may take (per axis, from the stance foot), m
    /// (default 0.15); pushes that need more fell the double.
    pub max_step: f64,
    /// Sole size, m.
    pub sole: SoleGeometry,
    /// Trunk roll sway amplitude, rad (default 0.04).
    pub roll_sway: f64,
    /// Trunk pitch sway amplitude, rad (default 0.015).
    pub pitch_sway: f64,
    /// Trunk yaw sway amplitude, rad (default 0.05).
    pub yaw_sway: f64,
    /// CoM motion relative to the trunk, m (default 0.01).
    pub com_sway: f64,
    /// Swing foot lift, m (default 0.03).
    pub lift: f64,
    /// Accelerometer noise, m/s² (default 0).
    pub accel_noise: f64,
    /// Control period, s (default 0.012).
    pub control_dt: f64,
    /// Integration substeps per control tick (default 12).
    pub substeps: usize,
    /// Noise seed.
    pub seed: u64,
    /// The double's own stepping controller re-plans the landing during the first
    /// 80% of each step, so it reacts to a push at once (default true). False: the
    /// landing is planned once, when the step begins, like a gait that does not react
    /// within a step; a push is then caught by the next step, or by a step request.
    pub replan_during_step: bool,
    /// Honour step requests ([`MotionCommand::step`]): the swing foot lands where a
    /// request for it asks, relative to the standing sole in the heading frame, and
    /// a request's following step is the next landing (default false). The step time
    /// is fixed: `RobotInfo::stepping` gives `step_time` as the shortest and longest
    /// step, so a reflex asks for no other timing.
    pub step_requests: bool,
}

impl Default for LipmParams {
    fn default() -> Self {
        Self {
            mass: 2.3,
            com_height: 0.25,
            trunk_above_com: 0.08,
            step_time: 0.25,
            foot_offset: 0.05,
            max_speed: 0.3,
            max_turn: 0.6,
            max_step: 0.15,
            sole: SoleGeometry {
                length: 0.10,
                width: 0.06,
            },
            roll_sway: 0.04,
            pitch_sway: 0.015,
            yaw_sway: 0.05,
            com_sway: 0.01,
            lift: 0.03,
            accel_noise: 0.0,
            control_dt: 0.012,
            substeps: 12,
            seed: 1,
            replan_during_step: true,
            step_requests: false,
        }
    }
}

/// Decodes the double's joint vector (see the module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct LipmKinematics;

fn pose6(q: &[f64]) -> Isometry3<f64> {
    let g = |i: usize| q.get(i).copied().unwrap_or(0.0);
    Isometry3::from_parts(
        Translation3::new(g(0), g(1), g(2)),
        UnitQuaternion::from_euler_angles(g(3), g(4), g(5)),
    )
}

fn encode6(p: &Isometry3<f64>, out: &mut [f64]) {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    out.copy_from_slice(&[t.x, t.y, t.z, r, pi, y]);
}

impl Kinematics for LipmKinematics {
    fn com_in_trunk(&self, q: &[f64]) -> [f64; 3] {
        let g = |i: usize| q.get(i).copied().unwrap_or(0.0);
        [g(0), g(1), g(2)]
    }

    fn soles_in_trunk(&self, q: &[f64]) -> [Isometry3<f64>; 2] {
        let s = |from: usize| pose6(q.get(from..).unwrap_or(&[]));
        [s(3), s(9)]
    }
}

/// The double.
#[derive(Clone, Debug)]
pub struct LipmDouble {
    p: LipmParams,
    info: RobotInfo,
    t: f64,
    /// CoM position and velocity (world, horizontal); height is constant.
    c: Vector2<f64>,
    v: Vector2<f64>,
    /// Walking heading, rad.
    heading: f64,
    /// Feet `[left, right]`: ground position and yaw.
    feet: [(Vector2<f64>, f64); 2],
    /// Where the swing foot started, and where it lands.
    swing_from: (Vector2<f64>, f64),
    swing_to: (Vector2<f64>, f64),
    stance: usize,
    step_t: f64,
    period: u64,
    speed: f64,
    turn: f64,
    walking: bool,
    fallen: bool,
    trunk_hist: [Vector3<f64>; 3],
    /// A push in progress: acceleration (world, m/s²) and time left (s).
    push: (Vector2<f64>, f64),
    /// A requested landing of the swing foot (relative to the standing sole, heading
    /// frame), and one asked for the step after it.
    requested: Option<Vector2<f64>>,
    following: Option<Vector2<f64>>,
    rng: u64,
    readings: RawReadings,
}

impl LipmDouble {
    /// A double standing on its right foot at the start of a step, heading along x.
    pub fn new(p: LipmParams) -> Self {
        let info = RobotInfo {
            name: "lipm_double".into(),
            model_key: "lipm-double-v1".into(),
            joint_names: (0..15).map(|i| format!("k{i}")).collect(),
            push_points: ["trunk_front", "trunk_rear", "trunk_left", "trunk_right"]
                .map(String::from)
                .to_vec(),
            has_foot_forces: true,
            sole: Some(p.sole),
            kinematics: Some(Arc::new(LipmKinematics)),
            max_speed: [p.max_speed, 0.0, p.max_turn],
            gait_frequency: 0.5 / p.step_time,
            com_height: p.com_height,
            stepping: p.step_requests.then_some(StepLimits {
                max_length: p.max_step,
                // The soles (`sole.width` wide) must not touch.
                min_width: p.sole.width + 0.01,
                max_width: p.max_step,
                min_step_time: p.step_time,
                max_step_time: p.step_time,
                swing_share: 1.0,
            }),
            protective: None,
            imu: None,
        };
        let w = (9.81 / p.com_height).sqrt();
        let e = (w * p.step_time).exp();
        // Lateral DCM offset of the periodic gait in place: 2·y0 = δ(e + 1).
        let delta = 2.0 * p.foot_offset / (e + 1.0);
        let right = Vector2::new(0.0, -p.foot_offset);
        let left = Vector2::new(0.0, p.foot_offset);
        // Start on the right foot with the DCM at right + (0, δ) and the CoM at rest
        // relative to it... i.e. c = ξ − v/ω with a velocity that makes the DCM offset.
        // Start on the right foot with the DCM ξ = c + v/ω where the periodic gait in
        // place has it, (0, δ) left of the stance foot; at rest (v = 0), c = ξ.
        let xi = right + Vector2::new(0.0, delta);
        let mut d = Self {
            info,
            t: 0.0,
            c: xi,
            v: Vector2::zeros(),
            heading: 0.0,
            feet: [(left, 0.0), (right, 0.0)],
            swing_from: (left, 0.0),
            swing_to: (left, 0.0),
            stance: 1,
            step_t: 0.0,
            period: 0,
            speed: 0.0,
            turn: 0.0,
            walking: false,
            fallen: false,
            trunk_hist: [Vector3::zeros(); 3],
            push: (Vector2::zeros(), 0.0),
            requested: None,
            following: None,
            rng: p.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            readings: RawReadings::default(),
            p,
        };
        d.swing_to = d.plan_step();
        let tp = d.trunk_pose().translation.vector;
        d.trunk_hist = [tp; 3];
        d.update_readings();
        d
    }

    fn omega(&self) -> f64 {
        (9.81 / self.p.com_height).sqrt()
    }

    /// Gait phase: Θ = 0 in the middle of right single support, ±π of left.
    fn phase(&self) -> f64 {
        let s = self.step_t / self.p.step_time;
        let base = if self.stance == 1 {
            -PI / 2.0
        } else {
            PI / 2.0
        };
        let th = base + PI * s;
        wrap_angle(th)
    }

    /// Where the swing foot lands: where a step request asks, else from the DCM at
    /// the end of this step.
    fn plan_step(&self) -> (Vector2<f64>, f64) {
        if let Some(r) = self.requested {
            let (cos, sin) = (self.heading.cos(), self.heading.sin());
            let p = self.feet[self.stance].0;
            return (
                p + Vector2::new(cos * r.x - sin * r.y, sin * r.x + cos * r.y),
                self.heading,
            );
        }
        self.dcm_step()
    }

    /// The double's own stepping controller: the landing from the DCM at the end of
    /// this step.
    fn dcm_step(&self) -> (Vector2<f64>, f64) {
        let w = self.omega();
        let tp = self.p.step_time;
        let e = (w * tp).exp();
        let p = self.feet[self.stance].0;
        let xi = self.c + self.v / w;
        let rest = (tp - self.step_t).max(0.0);
        let xi_end = p + (xi - p) * (w * rest).exp();
        let heading = self.heading + self.turn * rest;
        let (cos, sin) = (heading.cos(), heading.sin());
        let length = self.speed * tp;
        let delta = 2.0 * self.p.foot_offset / (e + 1.0);
        // Next stance is the swing foot: left (0) steps to the left of the DCM.
        let side = if self.stance == 1 { 1.0 } else { -1.0 };
        let d_local = Vector2::new(length / (e - 1.0), -side * delta);
        let d = Vector2::new(
            cos * d_local.x - sin * d_local.y,
            sin * d_local.x + cos * d_local.y,
        );
        let mut target = xi_end - d;
        let step = target - p;
        let clamped = step.map(|s| s.clamp(-self.p.max_step, self.p.max_step));
        target = p + clamped;
        (target, heading)
    }

    fn normal(&mut self) -> f64 {
        let mut u = || {
            self.rng ^= self.rng << 13;
            self.rng ^= self.rng >> 7;
            self.rng ^= self.rng << 17;
            ((self.rng >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (TAU * b).cos()
    }

    /// Trunk attitude (roll, pitch, yaw) now.
    fn trunk_rpy(&self) -> (f64, f64, f64) {
        let ph = self.phase();
        let a = if self.walking { 1.0 } else { 0.3 };
        (
            a * self.p.roll_sway * ph.sin(),
            a * self.p.pitch_sway * (2.0 * ph).cos(),
            self.heading + a * self.p.yaw_sway * ph.sin(),
        )
    }

    fn com_in_trunk(&self) -> Vector3<f64> {
        let ph = self.phase();
        Vector3::new(
            self.p.com_sway * (2.0 * ph).sin(),
            0.5 * self.p.com_sway * ph.cos(),
            -self.p.trunk_above_com,
        )
    }

    fn trunk_rotation(&self) -> UnitQuaternion<f64> {
        let (r, p, y) = self.trunk_rpy();
        UnitQuaternion::from_euler_angles(r, p, y)
    }

    /// Trunk pose in the world.
    pub fn trunk_pose(&self) -> Isometry3<f64> {
        let rot = self.trunk_rotation();
        let c = Vector3::new(self.c.x, self.c.y, self.p.com_height);
        Isometry3::from_parts(Translation3::from(c - rot * self.com_in_trunk()), rot)
    }

    fn sole_world(&self, side: usize) -> Isometry3<f64> {
        let (pos, yaw, z) = if side == self.stance {
            let (p, y) = self.feet[side];
            (p, y, 0.0)
        } else {
            let s = (self.step_t / self.p.step_time).clamp(0.0, 1.0);
            let (a, ya) = self.swing_from;
            let (b, yb) = self.swing_to;
            let blend = 0.5 - 0.5 * (PI * s).cos();
            (
                a + (b - a) * blend,
                ya + (yb - ya) * blend,
                self.p.lift * (PI * s).sin(),
            )
        };
        Isometry3::from_parts(
            Translation3::new(pos.x, pos.y, z),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        )
    }

    fn update_readings(&mut self) {
        let trunk = self.trunk_pose();
        let inv = trunk.inverse();
        let mut q = vec![0.0; 15];
        let c = self.com_in_trunk();
        q[..3].copy_from_slice(&[c.x, c.y, c.z]);
        for side in 0..2 {
            let s = inv * self.sole_world(side);
            encode6(&s, &mut q[3 + 6 * side..9 + 6 * side]);
        }
        let h = self.p.control_dt / self.p.substeps as f64;
        let [a, b, c3] = self.trunk_hist;
        let acc = (c3 - 2.0 * b + a) / (h * h);
        let spec = trunk.rotation.inverse() * (acc + Vector3::new(0.0, 0.0, 9.81));
        let n = self.p.accel_noise;
        let noise = [self.normal() * n, self.normal() * n, self.normal() * n];
        let ph = self.phase();
        let w = PI / self.p.step_time;
        let a = if self.walking { 1.0 } else { 0.3 };
        let mut feet = [FootForceReading::default(); 2];
        if !self.fallen {
            feet[self.stance].normal_force = self.p.mass * 9.81;
        }
        self.readings = RawReadings {
            t: self.t,
            imu: ImuReading {
                accel_x: spec.x + noise[0],
                accel_y: spec.y + noise[1],
                accel_z: Some(spec.z + noise[2]),
                gyro_roll: a * self.p.roll_sway * w * ph.cos(),
                gyro_pitch: -a * self.p.pitch_sway * 2.0 * w * (2.0 * ph).sin(),
                gyro_yaw: None,
            },
            joint_positions: q,
            joint_torques: Vec::new(),
            feet: Some(feet),
            gait: GaitReading {
                phase: ph,
                speed: [
                    self.speed / self.p.max_speed,
                    0.0,
                    self.turn / self.p.max_turn,
                ],
                walking: self.walking,
                period: self.period,
            },
        };
    }

    fn substep(&mut self, h: f64) {
        if !self.fallen {
            let w2 = 9.81 / self.p.com_height;
            let p = self.feet[self.stance].0;
            let mut acc = (self.c - p) * w2;
            if self.push.1 > 0.0 {
                let share = (self.push.1 / h).min(1.0);
                acc += self.push.0 * share;
                self.push.1 -= h;
            }
            self.v += acc * h;
            self.c += self.v * h;
            if (self.c - p).norm() > 0.25 {
                self.fallen = true;
            }
        }
        self.heading += self.turn * h;
        self.step_t += h;
        if self.step_t >= self.p.step_time {
            // Touchdown: the swing foot becomes the stance foot.
            let swing = 1 - self.stance;
            self.feet[swing] = self.swing_to;
            self.stance = swing;
            self.step_t -= self.p.step_time;
            if self.stance == 0 {
                self.period += 1;
            }
            self.swing_from = self.feet[1 - self.stance];
            self.requested = self.following.take();
            self.swing_to = self.plan_step();
        } else if self.step_t < 0.8 * self.p.step_time
            && (self.p.replan_during_step || self.requested.is_some())
        {
            // Re-plan during the step (reacts to pushes).
            self.swing_to = self.plan_step();
        }
        let tp = self.trunk_pose().translation.vector;
        self.trunk_hist = [self.trunk_hist[1], self.trunk_hist[2], tp];
    }
}

impl Robot for LipmDouble {
    fn info(&self) -> &RobotInfo {
        &self.info
    }

    fn readings(&self) -> &RawReadings {
        &self.readings
    }

    fn ground_truth(&self) -> GroundTruth {
        let trunk = self.trunk_pose();
        let up = trunk.rotation.inverse() * Vector3::z();
        let tilt = up.z.clamp(-1.0, 1.0).acos();
        let stance = self.feet[self.stance].0;
        GroundTruth {
            t: self.t,
            roll: up.y.atan2(up.z),
            pitch: (-up.x).clamp(-1.0, 1.0).asin(),
            tilt: if self.fallen { PI / 2.0 } else { tilt },
            roll_rate: self.readings.imu.gyro_roll,
            pitch_rate: self.readings.imu.gyro_pitch,
            com: [self.c.x, self.c.y, self.p.com_height],
            com_velocity: [self.v.x, self.v.y, 0.0],
            cop: Some([stance.x, stance.y]),
            trunk_height: trunk.translation.vector.z,
            trunk_position: [
                trunk.translation.x,
                trunk.translation.y,
                trunk.translation.z,
            ],
            trunk_yaw: {
                let x = trunk.rotation * Vector3::x();
                x.y.atan2(x.x)
            },
            fallen: self.fallen,
            body_contact: self.fallen,
            legs_distance: f64::INFINITY,
            gyro_bias: [f64::NAN; 2],
        }
    }

    fn support_polygon(&self) -> Vec<[f64; 2]> {
        let mut pts = [[0.0; 2]; 16];
        let mut n = 0;
        for side in 0..2 {
            let s = self.sole_world(side);
            sole_part_below(
                &s,
                self.p.sole.length,
                self.p.sole.width,
                0.01,
                &mut pts,
                &mut n,
            );
        }
        SupportPolygon::hull(&pts[..n]).vertices().to_vec()
    }

    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        let cmd = cmd.sanitized();
        let target = cmd.scaled_target();
        self.walking = !cmd.stop && target.iter().any(|v| v.abs() > 1e-6);
        let (speed, turn) = if self.walking {
            (target[0] * self.p.max_speed, target[2] * self.p.max_turn)
        } else {
            (0.0, 0.0)
        };
        self.speed = speed;
        self.turn = turn;
        if self.p.step_requests
            && let Some(r) = cmd.step.filter(|r| r.is_valid())
            && r.leg.index() == 1 - self.stance
        {
            self.requested = Some(Vector2::new(r.landing[0], r.landing[1]));
            self.following = r.following.map(|f| Vector2::new(f[0], f[1]));
        }
        let h = self.p.control_dt / self.p.substeps as f64;
        for _ in 0..self.p.substeps {
            self.substep(h);
        }
        self.t += self.p.control_dt;
        self.update_readings();
        Ok(())
    }

    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError> {
        match disturbance {
            Disturbance::Push(push) => {
                let dir = match push.point.as_str() {
                    "trunk_front" => Vector2::new(-1.0, 0.0),
                    "trunk_rear" => Vector2::new(1.0, 0.0),
                    "trunk_left" => Vector2::new(0.0, -1.0),
                    "trunk_right" => Vector2::new(0.0, 1.0),
                    other => {
                        return Err(RobotError::UnknownPushPoint {
                            point: other.to_string(),
                            known: self.info.push_points.clone(),
                        });
                    }
                };
                let (c, s) = (self.heading.cos(), self.heading.sin());
                let d = Vector2::new(c * dir.x - s * dir.y, s * dir.x + c * dir.y);
                let dv = push.impulse / self.p.mass;
                let h = self.p.control_dt / self.p.substeps as f64;
                // The force acts for its duration (at least one substep), moving the
                // CoM and showing in the IMU like a real push.
                let duration = if push.duration.is_finite() {
                    push.duration.max(h)
                } else {
                    h
                };
                self.push = (d * (dv / duration), duration);
                Ok(())
            }
            Disturbance::Wall(_) => Err(RobotError::Unsupported {
                robot: "lipm_double".into(),
                what: "walls".into(),
            }),
        }
    }
}

/// Point in the world of the double's trunk frame origin and its heading, for the
/// estimation-error comparison.
pub fn lipm_truth_frame(d: &LipmDouble) -> (Point3<f64>, f64) {
    let t = d.trunk_pose();
    (
        Point3::from(t.translation.vector),
        upright_plugins::ground_frame::heading(&t),
    )
}
