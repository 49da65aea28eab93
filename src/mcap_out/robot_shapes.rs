//! `/scene/robot`: the robot's collision shapes, one `foxglove.SceneUpdate` at the
//! first tick. Each link is an entity `link/<name>` in the link's own frame
//! (`frame_id` = the link name, `frame_locked`: it moves with the link's transform on
//! `/tf`), with lifetime 0 (shown until the end). Its own topic, not `/scene`, so
//! that a player that seeks (and shows the last message of each topic before the
//! time sought) still has the robot.
//!
//! Shapes as [`ShapeKind`] says, m: a box is a cube primitive, a sphere a sphere
//! (size = diameter), a cylinder a cylinder (size = its bounding box, the axis z),
//! a capsule a cylinder with a sphere at each end, a mesh a triangle list (three
//! points per triangle).

use serde_json::{Value, json};
use upright_core::nalgebra::{Isometry3, Translation3};
use upright_core::{LinkShape, SceneSeries, ShapeKind};

use super::json::{color, forever, pose, time, vector};

/// The colour of the robot's shapes (grey-blue, opaque).
const BODY: [f64; 4] = [0.55, 0.62, 0.75, 1.0];

/// The primitives of one link's entity, by the entity's field names.
#[derive(Default)]
struct Primitives {
    cubes: Vec<Value>,
    spheres: Vec<Value>,
    cylinders: Vec<Value>,
    triangles: Vec<Value>,
}

fn sphere(p: &Isometry3<f64>, radius: f64) -> Value {
    let d = 2.0 * radius;
    json!({ "pose": pose(p), "size": vector([d; 3]), "color": color(BODY) })
}

fn cylinder(p: &Isometry3<f64>, radius: f64, length: f64) -> Value {
    let d = 2.0 * radius;
    json!({
        "pose": pose(p),
        "size": vector([d, d, length]),
        "bottom_scale": 1.0,
        "top_scale": 1.0,
        "color": color(BODY),
    })
}

impl Primitives {
    fn add(&mut self, s: &LinkShape) {
        let p = &s.pose;
        match &s.kind {
            ShapeKind::Box { size } => self.cubes.push(json!({
                "pose": pose(p),
                "size": vector(*size),
                "color": color(BODY),
            })),
            ShapeKind::Sphere { radius } => self.spheres.push(sphere(p, *radius)),
            ShapeKind::Cylinder { radius, length } => {
                self.cylinders.push(cylinder(p, *radius, *length));
            }
            ShapeKind::Capsule { radius, length } => {
                self.cylinders.push(cylinder(p, *radius, *length));
                for end in [-0.5, 0.5] {
                    let at = p * Translation3::new(0.0, 0.0, end * length);
                    self.spheres.push(sphere(&at, *radius));
                }
            }
            ShapeKind::Mesh {
                vertices,
                triangles,
            } => {
                let points: Vec<Value> = triangles
                    .iter()
                    .flatten()
                    .filter_map(|&k| vertices.get(k as usize))
                    .map(|v| vector(*v))
                    .collect();
                self.triangles.push(json!({
                    "pose": pose(p),
                    "points": points,
                    "color": color(BODY),
                    "colors": [],
                    "indices": [],
                }));
            }
        }
    }
}

/// The `foxglove.SceneUpdate` of the robot's shapes, stamped `ns`; `None` for a
/// scene without links.
pub fn message(scene: &SceneSeries, ns: u64) -> Option<Value> {
    if scene.links.is_empty() {
        return None;
    }
    let entities: Vec<Value> = scene
        .links
        .iter()
        .map(|link| {
            let mut p = Primitives::default();
            for s in &link.shapes {
                p.add(s);
            }
            json!({
                "timestamp": time(ns),
                "frame_id": link.name,
                "id": format!("link/{}", link.name),
                "lifetime": forever(),
                "frame_locked": true,
                "metadata": [],
                "arrows": [],
                "cubes": p.cubes,
                "spheres": p.spheres,
                "cylinders": p.cylinders,
                "lines": [],
                "triangles": p.triangles,
                "texts": [],
                "models": [],
            })
        })
        .collect();
    Some(json!({ "deletions": [], "entities": entities }))
}
