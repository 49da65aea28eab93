//! `/tf`: every link's world pose at one tick, as one `foxglove.FrameTransforms`
//! message (a batch, so that the last message before any time holds the whole
//! robot: a player that seeks shows every link).
//!
//! Each transform has parent frame [`WORLD`] and child frame the link's name; its
//! translation (m) and rotation (unit quaternion) take a point from the link's frame
//! to the world frame (z up, the ground at z = 0). A link whose pose is not finite
//! (a diverging simulation) is left out of its tick.

use serde_json::{Value, json};
use upright_core::SceneSeries;

use super::json::{finite_pose, quaternion, time, vector};

/// The fixed frame every pose and ground-plane entity is given in.
pub const WORLD: &str = "world";

/// The `foxglove.FrameTransforms` message of tick `i` (at `ns` nanoseconds).
pub fn message(scene: &SceneSeries, i: usize, ns: u64) -> Value {
    let transforms: Vec<Value> = scene
        .links
        .iter()
        .zip(scene.poses(i))
        .filter(|(_, p)| finite_pose(p))
        .map(|(link, p)| {
            json!({
                "timestamp": time(ns),
                "parent_frame_id": WORLD,
                "child_frame_id": link.name,
                "translation": vector(p.translation.vector.into()),
                "rotation": quaternion(&p.rotation),
            })
        })
        .collect();
    json!({ "transforms": transforms })
}
