//! What a robot's body looks like, for drawing a run in 3D (`run.mcap`): its links'
//! collision shapes, and the push it is being given.
//!
//! Ground truth: only for visualisation and judging, never shown to plugins (the
//! [`crate::Pipeline`] never sees these types). A robot describes its links once
//! ([`crate::Robot::scene_links`]: static, in each link's own frame) and reports
//! their world poses on request ([`crate::Robot::link_poses`]); the run records them
//! per tick only while a [`crate::scene_series::SceneSeries`] is recording.
//!
//! Frames: a link's frame is the frame its body moves in (for a URDF robot, the URDF
//! link frame); the world frame is the simulation's, z up, the ground at z = 0.
//! Lengths in m.

use nalgebra::Isometry3;

/// The geometry of one collision shape, centred on (and oriented by) its
/// [`LinkShape::pose`]. Lengths in m.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// A box with these full edge lengths along the pose's x, y and z.
    Box {
        /// Edge lengths (x, y, z), m.
        size: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder whose axis is the pose's z axis, centred on the pose.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along the axis, m.
        length: f64,
    },
    /// A capsule: the points within `radius` of the segment of `length` along the
    /// pose's z axis, centred on the pose.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the segment between the two hemispheres' centres, m.
        length: f64,
    },
    /// A closed triangle mesh (e.g. the convex hull a collision mesh is simulated
    /// as), vertices in the pose's frame.
    Mesh {
        /// Vertices, m.
        vertices: Vec<[f64; 3]>,
        /// Triangles as indices into `vertices`, counter-clockwise seen from
        /// outside.
        triangles: Vec<[u32; 3]>,
    },
}

/// One collision shape of a link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkShape {
    /// Where the shape sits in its link's frame.
    pub pose: Isometry3<f64>,
    /// Its geometry.
    pub kind: ShapeKind,
}

/// A link of a robot's body with its collision shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneLink {
    /// The link's name, unique among the robot's links (for a URDF robot, the URDF
    /// link name); the frame name its pose is published under.
    pub name: String,
    /// Its collision shapes, in the link's frame (may be empty).
    pub shapes: Vec<LinkShape>,
}

/// A push being applied: the force the robot was given by
/// [`crate::Robot::apply`], world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AppliedPush {
    /// Where the force acts, world frame, m.
    pub point: [f64; 3],
    /// The force, world frame, N (constant while the push lasts).
    pub force: [f64; 3],
}
