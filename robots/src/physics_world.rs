//! All of rapier's state for one simulated robot, cloneable for snapshots.
//!
//! `PhysicsPipeline` holds only workspace buffers (rapier's own note) and is not
//! `Clone`: a clone gets a fresh pipeline. The determinism test
//! (`tests/snapshot.rs`) checks that a clone stepped with the same commands gives
//! bit-identical readings.

use rapier3d::prelude::*;

/// The physics world of one robot.
pub struct PhysicsWorld3 {
    /// Gravity, m/s² (world z up).
    pub gravity: Vector,
    /// Integration parameters (dt, solver iterations).
    pub params: IntegrationParameters,
    /// rapier's step workspace.
    pub pipeline: PhysicsPipeline,
    /// Active/sleeping islands.
    pub islands: IslandManager,
    /// Broad phase.
    pub broad_phase: DefaultBroadPhase,
    /// Narrow phase (contact pairs, manifolds, warm-start impulses).
    pub narrow_phase: NarrowPhase,
    /// Rigid bodies.
    pub bodies: RigidBodySet,
    /// Colliders.
    pub colliders: ColliderSet,
    /// Impulse joints (unused by the robot, needed by the pipeline).
    pub impulse_joints: ImpulseJointSet,
    /// Multibody joints (the robot).
    pub multibody_joints: MultibodyJointSet,
    /// Soft bodies (unused).
    pub soft_bodies: SoftBodySet,
    /// CCD solver.
    pub ccd: CCDSolver,
}

impl Clone for PhysicsWorld3 {
    fn clone(&self) -> Self {
        Self {
            gravity: self.gravity,
            params: self.params,
            pipeline: PhysicsPipeline::new(),
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            impulse_joints: self.impulse_joints.clone(),
            multibody_joints: self.multibody_joints.clone(),
            soft_bodies: self.soft_bodies.clone(),
            ccd: self.ccd.clone(),
        }
    }
}

impl std::fmt::Debug for PhysicsWorld3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsWorld3")
            .field("bodies", &self.bodies.len())
            .field("colliders", &self.colliders.len())
            .field("dt", &self.params.dt)
            .finish()
    }
}

impl PhysicsWorld3 {
    /// An empty world with gravity along −z and time step `dt` (s).
    pub fn new(dt: f64, solver_iterations: usize, pgs_iterations: usize) -> Self {
        let params = IntegrationParameters {
            dt: dt as Real,
            num_solver_iterations: solver_iterations.max(1),
            num_internal_pgs_iterations: pgs_iterations.max(1),
            ..IntegrationParameters::default()
        };
        Self {
            gravity: Vector::new(0.0, 0.0, -9.81),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One physics step (rapier's `PhysicsPipeline::step`).
    pub fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
