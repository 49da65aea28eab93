//! The simulated Jupp humanoid: a rapier3d multibody driven by the gait engine
//! through position servos, with a trunk IMU, foot force sensors and encoders.
//!
//! Physics runs at `physics_dt` (1 ms by default) below the control tick; each
//! [`Robot::step`] runs the gait once and `control_dt / physics_dt` physics steps.
//!
//! *Fallen* (ground truth): the trunk is tilted more than `fall_tilt` (default 1.0 rad,
//! 57°) from vertical, or the trunk origin is lower than half its standing height, or
//! the trunk, head, pelvis or an arm touches the ground. `legs_distance` says how
//! close the legs come (the simulation has no leg-to-leg contact, so they could pass
//! through each other; the run's judge can count that as a fall after a push).
//! `body_contact` is any contact of a part other than the soles with the ground.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use upright_core::{
    AppliedPush, Disturbance, GroundTruth, ImpactSample, MotionCommand, RawReadings, Robot,
    RobotError, RobotInfo, SceneLink, Wall,
};

use crate::error::RobotBuildError;
use crate::foot_sensors::{ContactSum, contact_sum, foot_reading};
use crate::gait_engine::{GaitEngine, GaitOutput, GaitParams};
use crate::ground_truth::{attitude, convex_hull, sole_support_part};
use crate::impact_meter::{ImpactMeter, ImpactParts};
use crate::imu_model::ImuModel;
use crate::jupp_build as build;
use crate::jupp_description::JuppDescription;
use crate::kinematics::KinematicTree;
use crate::leg_ik::LegKinematics;
use crate::physics_world::PhysicsWorld3;
use crate::push::ActivePush;
use crate::servo::{ServoSpec, ServoState};

/// Options of a simulated Jupp beyond its description.
#[derive(Clone, Debug, PartialEq)]
pub struct JuppOptions {
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Control period, s.
    pub control_dt: f64,
    /// Physics step, s.
    pub physics_dt: f64,
    /// Sensor noise, bias and quantisation on.
    pub noise: bool,
    /// Foot force sensors present.
    pub foot_sensors: bool,
    /// rapier solver iterations (substeps) per physics step.
    pub solver_iterations: usize,
    /// rapier internal PGS iterations per solver iteration.
    pub pgs_iterations: usize,
    /// Tilt beyond which the robot counts as fallen, rad.
    pub fall_tilt: f64,
    /// Half the side of the square ground tile, m. The tile is flat and follows the
    /// robot: when the trunk is more than half this from the tile's centre along x or
    /// y (world frame), the tile moves under it in steps of half this size, so a walk
    /// of any length stays on the ground. Walks that stay within that distance of the
    /// origin never move it.
    pub ground_half_size: f64,
}

impl Default for JuppOptions {
    fn default() -> Self {
        Self {
            seed: 0,
            control_dt: 0.012,
            physics_dt: 0.001,
            noise: true,
            foot_sensors: true,
            solver_iterations: 1,
            pgs_iterations: 8,
            fall_tilt: 1.0,
            ground_half_size: 50.0,
        }
    }
}

/// What a collider is part of, for the ground contacts: a sole, a limb, or a part
/// whose ground contact is a fall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    Sole,
    Limb,
    Fall,
}

/// Immutable data shared between clones.
#[derive(Debug)]
struct Shared {
    desc: JuppDescription,
    legs: LegKinematics,
    /// How each joint is driven.
    joints: build::JointMap,
    specs: Vec<ServoSpec>,
    /// Multibody link id of each joint in readings order.
    joint_links: Vec<usize>,
    /// Body handle of each URDF link (tree order of the kinematic tree).
    link_bodies: Vec<RigidBodyHandle>,
    /// Name of each link of `link_bodies`, same order.
    link_names: Vec<String>,
    trunk_body: RigidBodyHandle,
    foot_bodies: [RigidBodyHandle; 2],
    soles: [ColliderHandle; 2],
    ground: ColliderHandle,
    ground_body: RigidBodyHandle,
    parts: Vec<(ColliderHandle, Part)>,
    /// Colliders of the left `[0]` and right `[1]` leg (hip to foot), which collide
    /// with each other and the ground.
    leg_colliders: [Vec<ColliderHandle>; 2],
    mb: MultibodyIndex,
    push_points: Vec<(usize, Point3<f64>, Vector3<f64>)>,
    sole_offset: [Isometry3<f64>; 2],
    imu_pose: Isometry3<f64>,
    stand_height: f64,
    substeps: u32,
    opts: JuppOptions,
    /// What the impact measures watch.
    impact: ImpactParts,
}

/// The simulated Jupp robot. `Clone` copies the whole simulation.
#[derive(Clone, Debug)]
pub struct JuppRobot {
    sh: Arc<Shared>,
    info: RobotInfo,
    world: PhysicsWorld3,
    gait: GaitEngine,
    imu: ImuModel,
    servos: Vec<ServoState>,
    goal: Vec<f64>,
    prev_goal: Vec<f64>,
    goal_vel: Vec<f64>,
    push: Option<ActivePush>,
    imu_vel: Vector3<f64>,
    ticks: u64,
    readings: RawReadings,
    feet: [ContactSum; 2],
    /// The impact measures of the last control tick.
    impact: ImpactMeter,
    /// Wall-clock time spent inside rapier's `PhysicsPipeline::step` (profiling).
    rapier_time: std::time::Duration,
}

/// A rapier pose as an f64 isometry.
pub(crate) fn iso(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(
            f64::from(p.translation.x),
            f64::from(p.translation.y),
            f64::from(p.translation.z),
        ),
        UnitQuaternion::new_normalize(Quaternion::new(
            f64::from(p.rotation.w),
            f64::from(p.rotation.x),
            f64::from(p.rotation.y),
            f64::from(p.rotation.z),
        )),
    )
}

/// An f64 isometry as a rapier pose.
pub(crate) fn pose_f32(p: &Isometry3<f64>) -> Pose {
    let (t, q) = (p.translation.vector, p.rotation);
    Pose::from_parts(
        rv(&t),
        Rotation::from_xyzw(q.i as Real, q.j as Real, q.k as Real, q.w as Real),
    )
}

/// The new centre (x, y) of the ground tile, m, world frame, when the trunk at
/// `trunk` (x, y) is more than `step` from the tile's centre `centre` along x or y:
/// the trunk's position rounded to a multiple of `step` on both axes (exact in f32
/// for the multiples of a whole `step`). `None` while the trunk is within `step`.
fn ground_tile_centre(trunk: [Real; 2], centre: [Real; 2], step: Real) -> Option<(Real, Real)> {
    let far = (0..2).any(|i| (trunk[i] - centre[i]).abs() > step);
    far.then(|| {
        (
            (trunk[0] / step).round() * step,
            (trunk[1] / step).round() * step,
        )
    })
}

fn v3(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

fn rv(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as Real, v.y as Real, v.z as Real)
}

/// Gait posture → joint goals (readings order).
fn posture_goals(sh: &Shared, out: &GaitOutput, goals: &mut [f64]) {
    sh.joints.write_goals(&sh.legs, out, goals);
}

impl JuppRobot {
    /// Builds the robot from a description and URDF text standing on flat ground.
    ///
    /// # Errors
    /// [`RobotBuildError`] naming the file and field at fault.
    pub fn new(
        desc: JuppDescription,
        urdf_text: &str,
        urdf_file: &str,
        opts: JuppOptions,
    ) -> Result<Self, RobotBuildError> {
        let urdf = crate::urdf_prepare::prepare(
            crate::jupp_description::parse_urdf(urdf_text, urdf_file)?,
            &desc.trunk_link,
            urdf_file,
        )?;
        crate::urdf_prepare::check_soles(&urdf, &desc, urdf_file)?;
        let tree = KinematicTree::new(&urdf, &desc, urdf_file)?;
        let legs = LegKinematics::new(&tree, &desc, urdf_file)?;
        let joints = build::JointMap::new(&desc, &tree, urdf_file)?;
        let specs: Vec<ServoSpec> = desc.joints.iter().map(|j| desc.servo(j.role)).collect();
        let n = desc.joints.len();

        // Initial posture and the height that puts the soles on the ground.
        let mut gait = GaitEngine::new(desc.gait);
        gait.set_geometry(build::step_geometry(&legs));
        let out = gait.posture();
        let mut goals = vec![0.0; n];
        joints.write_goals(&legs, &out, &mut goals);
        let mut poses = Vec::new();
        tree.link_poses(&goals, &mut poses);
        let trunk_rot = UnitQuaternion::from_euler_angles(0.0, out.lean, 0.0);
        let stand_height = build::stand_height(&tree, &desc, &poses, trunk_rot);

        // The physics world: the ground, then the robot's bodies, colliders and
        // joints (in this order: the rapier handles follow it).
        let dt = opts.physics_dt;
        desc.leg_servo
            .check_step("robot description", "leg_servo", dt)?;
        desc.arm_servo
            .check_step("robot description", "arm_servo", dt)?;
        let mut world = PhysicsWorld3::new(dt, opts.solver_iterations, opts.pgs_iterations);
        let mu = desc.sole_friction as Real;
        let (ground_body, ground) = build::insert_ground(&mut world, opts.ground_half_size, mu)?;
        let handles = build::insert_urdf(&mut world, &urdf, stand_height, out.lean, mu);
        let link_bodies = build::link_bodies(&mut world, &tree, &urdf, &handles, urdf_file)?;
        let link_names: Vec<String> = tree.links.iter().map(|l| l.name.clone()).collect();
        let trunk_body = link_bodies[0];
        let foot_bodies = [link_bodies[tree.feet[0]], link_bodies[tree.feet[1]]];
        let soles = build::sole_colliders(&world, foot_bodies, &desc, urdf_file)?;
        let (parts, leg_colliders) = build::collider_parts(&world, &tree, &link_bodies);
        let mb = build::trunk_multibody(&world, trunk_body, urdf_file)?;
        let joint_links = build::joint_links(&world, &desc, &urdf, &handles, urdf_file)?;
        build::pose_multibody(
            &mut world,
            mb,
            &joint_links,
            &goals,
            &specs,
            build::JointPassive {
                damping: desc.joint_damping,
                armature: desc.joint_armature,
                friction: desc.joint_friction,
            },
            opts.physics_dt,
            urdf_file,
        )?;

        // Push points, the robot's info, sensors and servos.
        let push_points = build::push_points(&desc, &tree)?;
        let info = build::robot_info(
            &urdf.name,
            &desc,
            &opts,
            &tree,
            &poses,
            stand_height,
            trunk_rot,
        );
        let substeps = ((opts.control_dt / opts.physics_dt).round() as u32).max(1);
        let imu = ImuModel::new(desc.imu, opts.noise, opts.seed);
        let imu_pose = desc.imu_pose();
        let sole_offset = tree.sole_offset;
        let servos = build::servo_states(&goals);
        let impact = ImpactParts::new(
            &world,
            ground,
            link_bodies
                .iter()
                .copied()
                .zip(link_names.iter().cloned())
                .collect(),
            &tree.feet,
            &poses,
        );
        let meter = ImpactMeter::new(&impact, n);
        let sh = Shared {
            desc,
            legs,
            joints,
            specs,
            joint_links,
            link_bodies,
            link_names,
            trunk_body,
            foot_bodies,
            soles,
            ground,
            ground_body,
            parts,
            leg_colliders,
            mb,
            push_points,
            sole_offset,
            imu_pose,
            stand_height,
            substeps,
            opts,
            impact,
        };
        let mut r = Self {
            sh: Arc::new(sh),
            info,
            world,
            gait,
            imu,
            servos,
            goal: goals.clone(),
            prev_goal: goals.clone(),
            goal_vel: vec![0.0; n],
            push: None,
            imu_vel: Vector3::zeros(),
            ticks: 0,
            readings: RawReadings {
                joint_positions: vec![0.0; n],
                joint_torques: vec![0.0; n],
                ..RawReadings::default()
            },
            feet: [ContactSum::default(); 2],
            impact: meter,
            rapier_time: std::time::Duration::ZERO,
        };
        r.imu_vel = r.imu_point_velocity();
        // Settle the sensor filters on the standing state.
        let sf = r.imu_specific_force(Vector3::zeros());
        let rate = r.imu_rate();
        r.imu.filter(sf, rate, dt);
        r.update_readings();
        Ok(r)
    }

    /// The links whose ground contacts are the impact measures' top force
    /// (`upright_core::impact`): the trunk link, and the link reaching highest in
    /// the standing pose if that is not the trunk.
    pub fn top_links(&self) -> &[String] {
        &self.sh.impact.top_links
    }

    /// The default Jupp (embedded description files) with `opts`.
    ///
    /// # Errors
    /// Only if the embedded files are broken (a bug).
    pub fn default_robot(opts: JuppOptions) -> Result<Self, RobotBuildError> {
        let desc =
            JuppDescription::parse(crate::jupp_description::JUPP_RON, "<embedded jupp.ron>")?;
        Self::new(
            desc,
            crate::jupp_description::JUPP_URDF,
            "<embedded jupp.urdf>",
            opts,
        )
    }

    /// Replaces the gait parameters (before the first step).
    pub fn set_gait_params(&mut self, p: GaitParams) {
        let g = self.gait.geometry();
        self.gait = GaitEngine::new(p);
        self.gait.set_geometry(g);
        self.info.max_speed = p.max_speed;
        self.info.gait_frequency = p.frequency_hz;
    }

    /// Replaces the gait parameters keeping the gait's state (phase, speed, mode):
    /// for experiments that vary e.g. the stop parameters from a snapshot.
    pub fn set_gait_params_keep_state(&mut self, p: GaitParams) {
        self.gait.set_params(p);
        self.info.max_speed = p.max_speed;
        self.info.gait_frequency = p.frequency_hz;
    }

    /// Sets the model key reported in [`RobotInfo`].
    pub fn set_model_key(&mut self, key: String) {
        self.info.model_key = key;
    }

    /// The gait engine.
    pub fn gait(&self) -> &GaitEngine {
        &self.gait
    }

    /// The physics world (read-only), for measurement programs.
    pub fn world(&self) -> &PhysicsWorld3 {
        &self.world
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.ticks as f64 * self.sh.opts.control_dt
    }

    /// Trunk pose in the world.
    pub fn trunk_pose(&self) -> Isometry3<f64> {
        self.world
            .bodies
            .get(self.sh.trunk_body)
            .map(|b| iso(b.position()))
            .unwrap_or_else(Isometry3::identity)
    }

    /// Total linear momentum of the robot, world frame, kg·m/s.
    pub fn linear_momentum(&self) -> Vector3<f64> {
        let mut p = Vector3::zeros();
        for &h in &self.sh.link_bodies {
            if let Some(b) = self.world.bodies.get(h) {
                p += f64::from(b.mass()) * v3(b.linvel());
            }
        }
        p
    }

    /// Whole-body centre of mass and its velocity, world frame.
    pub fn com_state(&self) -> (Vector3<f64>, Vector3<f64>) {
        let (mut m, mut c, mut v) = (0.0, Vector3::zeros(), Vector3::zeros());
        for &h in &self.sh.link_bodies {
            if let Some(b) = self.world.bodies.get(h) {
                let mi = f64::from(b.mass());
                m += mi;
                c += mi * v3(b.center_of_mass());
                v += mi * v3(b.linvel());
            }
        }
        (c / m, v / m)
    }

    /// Runs one bare rapier `PhysicsPipeline::step` with the motors as they are (no
    /// gait, servos, sensors or checks): for benchmarks that time rapier alone.
    pub fn step_physics_only(&mut self) {
        self.world.step();
    }

    /// Wall-clock time spent so far inside rapier's `PhysicsPipeline::step`, s (for
    /// profiling; not part of the simulated state).
    pub fn rapier_seconds(&self) -> f64 {
        self.rapier_time.as_secs_f64()
    }

    /// Sum of the masses of the simulated links, kg.
    pub fn physics_mass(&self) -> f64 {
        self.sh
            .link_bodies
            .iter()
            .filter_map(|h| self.world.bodies.get(*h))
            .map(|b| f64::from(b.mass()))
            .sum()
    }

    /// Sets gravity (m/s², world z up); for tests of the push impulse.
    pub fn set_gravity(&mut self, g: [f64; 3]) {
        self.world.gravity = Vector::new(g[0] as Real, g[1] as Real, g[2] as Real);
    }

    /// True velocity of the IMU's sensor point, m/s, world frame (ground truth: what
    /// the simulated accelerometer differentiates every physics step).
    pub fn imu_point_velocity(&self) -> Vector3<f64> {
        let Some(b) = self.world.bodies.get(self.sh.trunk_body) else {
            return Vector3::zeros();
        };
        let p = iso(b.position()) * Point3::from(self.sh.imu_pose.translation.vector);
        v3(b.velocity_at_point(rv(&p.coords)))
    }

    /// True rotation of the IMU frame into the world frame (ground truth).
    pub fn imu_world_rotation(&self) -> UnitQuaternion<f64> {
        self.trunk_pose().rotation * self.sh.imu_pose.rotation
    }

    fn imu_specific_force(&self, accel: Vector3<f64>) -> [f64; 3] {
        let g = v3(self.world.gravity);
        let f = self.imu_world_rotation().inverse() * (accel - g);
        [f.x, f.y, f.z]
    }

    fn imu_rate(&self) -> [f64; 3] {
        let w = self
            .world
            .bodies
            .get(self.sh.trunk_body)
            .map(|b| v3(b.angvel()))
            .unwrap_or_default();
        let w = self.imu_world_rotation().inverse() * w;
        [w.x, w.y, w.z]
    }

    /// Centre (x, y) of the ground tile, m, world frame (see
    /// [`JuppOptions::ground_half_size`]).
    pub fn ground_centre(&self) -> [f64; 2] {
        self.world
            .bodies
            .get(self.sh.ground_body)
            .map(|b| {
                let t = b.position().translation;
                [f64::from(t.x), f64::from(t.y)]
            })
            .unwrap_or_default()
    }

    /// Ground truth: the pose of the sole frame of foot `side` (0 left, 1 right) in
    /// the world (centre of the sole's bottom face). For tests and probes only: a
    /// controller cannot see it.
    pub fn sole_pose(&self, side: usize) -> Isometry3<f64> {
        self.world
            .bodies
            .get(self.sh.foot_bodies[side])
            .map(|b| iso(b.position()) * self.sh.sole_offset[side])
            .unwrap_or_else(Isometry3::identity)
    }

    fn physics_step(&mut self) -> Result<(), RobotError> {
        let dt = self.sh.opts.physics_dt;
        let sh = Arc::clone(&self.sh);
        if let Some(mb) = self.world.multibody_joints.get_multibody_mut(sh.mb) {
            for (i, &l) in sh.joint_links.iter().enumerate() {
                let s = &mut self.servos[i];
                s.advance(self.goal[i], self.goal_vel[i], sh.specs[i].max_speed, dt);
                if let Some(link) = mb.link_mut(l) {
                    link.joint.data.set_motor(
                        JointAxis::AngX,
                        s.setpoint as Real,
                        s.setpoint_vel as Real,
                        sh.specs[i].stiffness as Real,
                        sh.specs[i].motor_damping(dt) as Real,
                    );
                }
            }
        }
        let mut end_push = false;
        if let Some(p) = &mut self.push
            && let Some(b) = self.world.bodies.get_mut(sh.link_bodies[p.link])
        {
            if p.steps_left > 0 {
                if !p.started {
                    let wp = iso(b.position()) * p.point;
                    b.add_force_at_point(rv(&p.force), rv(&wp.coords), true);
                    p.started = true;
                }
                p.steps_left -= 1;
            } else {
                b.reset_forces(true);
                b.reset_torques(true);
                end_push = true;
            }
        }
        if end_push {
            self.push = None;
        }
        let t0 = std::time::Instant::now();
        self.world.step();
        self.rapier_time += t0.elapsed();
        self.impact.after_physics_step(&self.world, &sh.impact, dt);
        // IMU: acceleration of the sensor point by finite differences.
        let v = self.imu_point_velocity();
        let a = (v - self.imu_vel) / dt;
        self.imu_vel = v;
        let sf = self.imu_specific_force(a);
        let rate = self.imu_rate();
        self.imu.filter(sf, rate, dt);
        self.check_state()
    }

    /// Moves the ground tile under the trunk once the trunk is more than half the
    /// tile's half size from its centre (see [`JuppOptions::ground_half_size`]).
    fn keep_ground_under_trunk(&mut self) {
        let Some(trunk) = self.world.bodies.get(self.sh.trunk_body) else {
            return;
        };
        let p = trunk.position().translation;
        let Some(ground) = self.world.bodies.get(self.sh.ground_body) else {
            return;
        };
        let c = ground.position().translation;
        let step = (self.sh.opts.ground_half_size / 2.0) as Real;
        if let Some((x, y)) = ground_tile_centre([p.x, p.y], [c.x, c.y], step) {
            // `get_mut` only when moving: it marks the body modified for rapier, and
            // taking it every tick changed the numbers (`zmp_capture_point.ron`'s
            // signals differed), though the tile stayed where it was.
            if let Some(g) = self.world.bodies.get_mut(self.sh.ground_body) {
                g.set_translation(Vector::new(x, y, c.z), false);
            }
        }
    }

    fn check_state(&self) -> Result<(), RobotError> {
        let t = self.time();
        let Some(b) = self.world.bodies.get(self.sh.trunk_body) else {
            return Err(RobotError::Diverged {
                t,
                reason: "trunk body missing".into(),
            });
        };
        let p = v3(b.position().translation);
        let v = v3(b.linvel());
        let w = v3(b.angvel());
        let (distance, speed, spin) = (p.norm(), v.norm(), w.norm());
        // A NaN speed or spin counts as diverged.
        let reason = if !p.iter().all(|x| x.is_finite()) {
            Some(format!("trunk position is not finite: {p:?}"))
        } else if distance > 1e3 {
            Some(format!(
                "trunk {distance:.1} m from the origin, beyond the simulated range of 1 km \
                 (rapier's f32 positions resolve only 0.06 mm there)"
            ))
        } else if speed.is_nan() || speed >= 50.0 {
            Some(format!("trunk speed {speed:.1} m/s"))
        } else if spin.is_nan() || spin >= 500.0 {
            Some(format!("trunk angular speed {spin:.1} rad/s"))
        } else {
            None
        };
        match reason {
            Some(reason) => Err(RobotError::Diverged { t, reason }),
            None => Ok(()),
        }
    }

    fn update_readings(&mut self) {
        let sh = Arc::clone(&self.sh);
        let dt = sh.opts.physics_dt;
        self.readings.t = self.time();
        if let Some(mb) = self.world.multibody_joints.get_multibody(sh.mb) {
            for (i, &l) in sh.joint_links.iter().enumerate() {
                if let Some(link) = mb.link(l) {
                    let q = f64::from(link.joint.coords()[3]);
                    let qd = mb
                        .joint_velocity(link)
                        .get(0)
                        .copied()
                        .map_or(0.0, f64::from);
                    let s = &sh.specs[i];
                    self.readings.joint_positions[i] = if sh.opts.noise { s.encode(q) } else { q };
                    let sv = &self.servos[i];
                    self.readings.joint_torques[i] = s.torque(sv.setpoint, sv.setpoint_vel, q, qd);
                    self.impact.end_tick(i, self.readings.joint_torques[i], qd);
                }
            }
        }
        for side in 0..2 {
            self.feet[side] = contact_sum(&self.world, sh.ground, sh.soles[side], dt);
        }
        self.readings.feet = sh
            .opts
            .foot_sensors
            .then(|| [0, 1].map(|s| foot_reading(&self.feet[s], &self.sole_pose(s))));
        self.readings.gait = self.gait.reading();
        self.readings.imu = self.imu.sample(sh.opts.control_dt);
    }

    /// Ground contacts: (total of every part, body contact, fall contact).
    fn ground_contacts(&self) -> (ContactSum, bool, bool) {
        let dt = self.sh.opts.physics_dt;
        let mut total = ContactSum::default();
        let (mut body, mut fall) = (false, false);
        for pair in self.world.narrow_phase.contact_pairs_with(self.sh.ground) {
            let other = if pair.collider1 == self.sh.ground {
                pair.collider2
            } else {
                pair.collider1
            };
            let s = contact_sum(&self.world, self.sh.ground, other, dt);
            if s.points == 0 && !pair.has_any_active_contact() {
                continue;
            }
            total.add(&s);
            let kind = self
                .sh
                .parts
                .iter()
                .find(|(c, _)| *c == other)
                .map_or(Part::Limb, |(_, k)| *k);
            match kind {
                Part::Sole => {}
                Part::Limb => body = true,
                Part::Fall => {
                    body = true;
                    fall = true;
                }
            }
        }
        (total, body, fall)
    }

    /// Smallest distance between a left-leg and a right-leg collision shape now, m
    /// (negative: how deep they overlap; infinite without leg colliders). The
    /// simulation has no leg-to-leg contact (rapier's multibody self-contacts are off:
    /// turned on between the legs they changed every trajectory and slowed the run;
    /// measurements: docs/jupp.md, "JuppRobot::legs_distance"), so the legs could pass
    /// through each other; the gait keeps every placed landing
    /// `StopParams::min_foot_gap` apart, and the run's judge can count legs that
    /// overlap after a push as a fall (`Judge::legs_overlap_m`).
    fn legs_distance(&self) -> f64 {
        let mut best = f64::INFINITY;
        for &a in &self.sh.leg_colliders[0] {
            for &b in &self.sh.leg_colliders[1] {
                let (Some(ca), Some(cb)) =
                    (self.world.colliders.get(a), self.world.colliders.get(b))
                else {
                    continue;
                };
                let (pa, sa, pb, sb) = (ca.position(), ca.shape(), cb.position(), cb.shape());
                let d = rapier3d::parry::query::distance(pa, sa, pb, sb)
                    .map_or(Real::INFINITY, |d| d.distance);
                let d = if d > 0.0 {
                    d
                } else {
                    // Overlapping: the (negative) penetration depth.
                    rapier3d::parry::query::contact(pa, sa, pb, sb, 0.0)
                        .ok()
                        .flatten()
                        .map_or(0.0, |c| c.dist.min(0.0))
                };
                best = best.min(f64::from(d));
            }
        }
        best
    }

    fn add_wall(&mut self, w: &Wall) -> Result<(), RobotError> {
        let ok = w.distance.is_finite() && w.angle_deg.is_finite() && w.height > 0.0;
        if !ok {
            return Err(RobotError::Build(format!("bad wall {w:?}")));
        }
        // In the robot's heading frame at the time the wall is placed (trunk position,
        // trunk yaw): the face's normal (pointing at the robot) is (−cos a, +sin a), so
        // for a > 0 the face looks towards the robot's left. The face crosses the
        // heading line at `distance` ahead of the trunk; the 10 cm thick, 6 m wide box
        // lies behind the face. At t = 0 this is the world x axis through the start.
        let truth = self.ground_truth();
        let yaw = if truth.trunk_yaw.is_finite() {
            truth.trunk_yaw
        } else {
            0.0
        };
        let [px, py, _] = truth.trunk_position;
        let a = w.angle_deg.to_radians();
        let th = 0.05;
        let (c, s) = (a.cos(), a.sin());
        let local = Vector3::new(w.distance + th * c, -th * s, 0.0);
        let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let centre = Vector3::new(px, py, w.height / 2.0) + heading * local;
        let col = ColliderBuilder::cuboid(th as Real, 3.0, (w.height / 2.0) as Real)
            .position(Pose::from_parts(
                rv(&centre),
                Rotation::from_rotation_z((yaw - a) as Real),
            ))
            .friction(0.5);
        self.world.colliders.insert(col);
        Ok(())
    }
}

impl Robot for JuppRobot {
    fn info(&self) -> &RobotInfo {
        &self.info
    }

    fn readings(&self) -> &RawReadings {
        &self.readings
    }

    fn ground_truth(&self) -> GroundTruth {
        let trunk = self.trunk_pose();
        let (roll, pitch, tilt) = attitude(&trunk.rotation);
        let w = self
            .world
            .bodies
            .get(self.sh.trunk_body)
            .map(|b| trunk.rotation.inverse() * v3(b.angvel()))
            .unwrap_or_default();
        let (com, comv) = self.com_state();
        let (contacts, body_contact, fall_contact) = self.ground_contacts();
        let h = trunk.translation.vector.z;
        let legs_distance = self.legs_distance();
        let fallen =
            tilt > self.sh.opts.fall_tilt || h < 0.5 * self.sh.stand_height || fall_contact;
        GroundTruth {
            t: self.time(),
            roll,
            pitch,
            tilt,
            roll_rate: w.x,
            pitch_rate: w.y,
            com: [com.x, com.y, com.z],
            com_velocity: [comv.x, comv.y, comv.z],
            cop: contacts.cop().map(|c| [c[0], c[1]]),
            trunk_height: h,
            trunk_position: [trunk.translation.x, trunk.translation.y, h],
            trunk_yaw: {
                let x = trunk.rotation * Vector3::x();
                x.y.atan2(x.x)
            },
            fallen,
            body_contact,
            legs_distance,
            gyro_bias: {
                let b = self.imu.gyro_bias();
                [b[0], b[1]]
            },
        }
    }

    fn support_polygon(&self) -> Vec<[f64; 2]> {
        let (l, w) = self.sh.desc.sole_size;
        let mut pts = Vec::with_capacity(16);
        for side in 0..2 {
            sole_support_part(&self.sole_pose(side), l, w, 0.01, &mut pts);
        }
        convex_hull(&mut pts)
    }

    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        let sh = Arc::clone(&self.sh);
        let out = self.gait.step(cmd, sh.opts.control_dt);
        self.prev_goal.copy_from_slice(&self.goal);
        posture_goals(&sh, &out, &mut self.goal);
        for i in 0..self.goal.len() {
            self.goal_vel[i] = (self.goal[i] - self.prev_goal[i]) / sh.opts.control_dt;
        }
        self.impact.begin_tick();
        for _ in 0..sh.substeps {
            self.physics_step()?;
        }
        self.keep_ground_under_trunk();
        self.ticks += 1;
        self.update_readings();
        Ok(())
    }

    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError> {
        match disturbance {
            Disturbance::Push(p) => {
                let Some(i) = self
                    .sh
                    .desc
                    .push_points
                    .iter()
                    .position(|q| q.name == p.point)
                else {
                    return Err(RobotError::UnknownPushPoint {
                        point: p.point.clone(),
                        known: self.info.push_points.clone(),
                    });
                };
                if !(p.impulse.is_finite() && p.duration.is_finite() && p.duration >= 0.0) {
                    return Err(RobotError::Build(format!("bad push {p:?}")));
                }
                let (link, point, dir) = self.sh.push_points[i];
                let pose = self
                    .world
                    .bodies
                    .get(self.sh.link_bodies[link])
                    .map(|b| iso(b.position()))
                    .unwrap_or_else(Isometry3::identity);
                let mut d = pose.rotation * dir;
                d.z = 0.0;
                let d = if d.norm() > 1e-9 {
                    d.normalize()
                } else {
                    pose.rotation * dir
                };
                // A push still running is replaced; its force is removed first.
                if let Some(old) = self.push.take()
                    && let Some(b) = self.world.bodies.get_mut(self.sh.link_bodies[old.link])
                {
                    b.reset_forces(true);
                    b.reset_torques(true);
                }
                self.push = Some(ActivePush::new(
                    link,
                    point,
                    d,
                    p.impulse,
                    p.duration,
                    self.sh.opts.physics_dt,
                ));
                Ok(())
            }
            Disturbance::Wall(w) => self.add_wall(w),
        }
    }

    fn reseed(&mut self, seed: u64) {
        self.imu.reseed(seed);
    }

    /// Every link of the kinematic tree (trunk first, URDF link names) with the
    /// shapes its colliders are simulated as.
    fn scene_links(&self) -> Vec<SceneLink> {
        self.sh
            .link_bodies
            .iter()
            .zip(&self.sh.link_names)
            .map(|(&h, name)| SceneLink {
                name: name.clone(),
                shapes: crate::scene_shapes::body_shapes(&self.world, h),
            })
            .collect()
    }

    fn link_poses(&self, out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        out.extend(self.sh.link_bodies.iter().map(|&h| {
            self.world
                .bodies
                .get(h)
                .map_or_else(Isometry3::identity, |b| iso(b.position()))
        }));
    }

    fn impact(&self) -> Option<&ImpactSample> {
        Some(self.impact.sample())
    }

    fn active_push(&self) -> Option<AppliedPush> {
        let p = self.push.as_ref()?;
        let b = self.world.bodies.get(*self.sh.link_bodies.get(p.link)?)?;
        let at = iso(b.position()) * p.point;
        Some(AppliedPush {
            point: at.coords.into(),
            force: p.force.into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::ground_tile_centre;

    #[test]
    fn ground_tile_stays_while_the_trunk_is_near_and_follows_it_in_whole_steps() {
        assert_eq!(ground_tile_centre([24.9, -24.9], [0.0, 0.0], 25.0), None);
        assert_eq!(
            ground_tile_centre([25.1, 3.0], [0.0, 0.0], 25.0),
            Some((25.0, 0.0))
        );
        assert_eq!(
            ground_tile_centre([-40.0, 62.6], [0.0, 50.0], 25.0),
            Some((-50.0, 75.0))
        );
        // Once moved, the tile stays until the trunk is a whole step away again.
        assert_eq!(ground_tile_centre([37.0, 0.0], [25.0, 0.0], 25.0), None);
    }
}
