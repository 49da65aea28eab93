//! `/scene`: what the simulation knows about the robot's balance, drawn in the world
//! frame, one `foxglove.SceneUpdate` per tick. Ground truth, for looking at a run.
//!
//! Each message is the whole picture of its tick: it first deletes every earlier
//! entity of the topic (`deletions`: ALL, stamped with the tick), then adds those
//! that exist at the tick (lifetime 0, `frame_id` [`WORLD`], not frame-locked):
//!
//! - `support_polygon`: the true support polygon ([`upright_core::Robot::support_polygon`]),
//!   a green line loop 1 mm above the ground; absent in the air.
//! - `capture_point`: the true instantaneous capture point `com + v / ω₀`,
//!   `ω₀ = √(g / com_z)` (from the `truth.com_*` columns, as
//!   [`upright_core::held_standing`] judges it), an orange sphere of 2 cm on the
//!   ground.
//! - `zmp`: the true centre of pressure of the ground contacts (`truth.cop_x/y`; on
//!   flat ground the ZMP), a magenta sphere of 2 cm on the ground; absent without
//!   contact.
//! - `push`: each push as a red arrow pointing along its force at the point it acts
//!   on, 1 m long per N·s of impulse, from the tick it fires for its duration but
//!   at least [`PUSH_SHOWN_S`] (a 10 ms push would otherwise be one frame);
//!   metadata `point`, `impulse_ns`, `force_n`, `duration_s`. Only for robots that
//!   say where they push ([`upright_core::Robot::active_push`]).

use serde_json::{Value, json};
use upright_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use upright_core::{PushMark, SceneSeries, TimeSeries};

use super::json::{color, forever, pose, time, vector};
use super::schemas::{DELETE_ALL, LINE_LOOP};
use super::transforms::WORLD;

/// Shortest time a push's arrow is shown, s.
pub const PUSH_SHOWN_S: f64 = 0.3;

/// Gravity for the capture point, m/s² (as `upright_core::held_standing`).
const G: f64 = 9.81;

/// Arrow length per N·s of impulse, m.
const ARROW_M_PER_NS: f64 = 1.0;

/// The truth columns the overlays read, by index in the series.
pub struct TruthColumns {
    com: [Option<usize>; 3],
    com_v: [Option<usize>; 2],
    cop: [Option<usize>; 2],
}

impl TruthColumns {
    /// Finds the columns in `series` (absent ones give no entity).
    pub fn new(series: &TimeSeries) -> Self {
        let c = |n: &str| series.column_index(n);
        Self {
            com: [c("truth.com_x"), c("truth.com_y"), c("truth.com_z")],
            com_v: [c("truth.com_vx"), c("truth.com_vy")],
            cop: [c("truth.cop_x"), c("truth.cop_y")],
        }
    }

    fn get(row: &[f64], c: Option<usize>) -> f64 {
        c.and_then(|c| row.get(c).copied()).unwrap_or(f64::NAN)
    }

    /// The true capture point of a row (ground plane, m), if finite.
    fn capture_point(&self, row: &[f64]) -> Option<[f64; 2]> {
        let [x, y, z] = self.com.map(|c| Self::get(row, c));
        let [vx, vy] = self.com_v.map(|c| Self::get(row, c));
        if z.is_nan() || z <= 0.0 {
            return None;
        }
        let k = (z / G).sqrt();
        let p = [x + vx * k, y + vy * k];
        p.iter().all(|v| v.is_finite()).then_some(p)
    }

    /// The true centre of pressure of a row (ground plane, m), if finite.
    fn cop(&self, row: &[f64]) -> Option<[f64; 2]> {
        let p = self.cop.map(|c| Self::get(row, c));
        p.iter().all(|v| v.is_finite()).then_some(p)
    }
}

/// An entity in the world frame with only the given primitives filled.
fn entity(id: &str, ns: u64, fill: &[(&str, Value)], metadata: Vec<Value>) -> Value {
    let mut e = json!({
        "timestamp": time(ns),
        "frame_id": WORLD,
        "id": id,
        "lifetime": forever(),
        "frame_locked": false,
        "metadata": metadata,
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [], "triangles": [], "texts": [], "models": [],
    });
    for (k, v) in fill {
        e[*k] = json!([v]);
    }
    e
}

fn ground_sphere(id: &str, ns: u64, at: [f64; 2], rgba: [f64; 4]) -> Value {
    let p = Isometry3::translation(at[0], at[1], 0.0);
    let s = json!({ "pose": pose(&p), "size": vector([0.02; 3]), "color": color(rgba) });
    entity(id, ns, &[("spheres", s)], Vec::new())
}

fn polygon(ns: u64, pts: &[[f64; 2]]) -> Value {
    let points: Vec<Value> = pts.iter().map(|p| vector([p[0], p[1], 0.001])).collect();
    let line = json!({
        "type": LINE_LOOP,
        "pose": pose(&Isometry3::identity()),
        "thickness": 0.004,
        "scale_invariant": false,
        "points": points,
        "color": color([0.1, 0.75, 0.2, 1.0]),
        "colors": [],
        "indices": [],
    });
    entity("support_polygon", ns, &[("lines", line)], Vec::new())
}

/// The arrow of a push, if the robot said where it acts and with which force.
fn push_arrow(k: usize, mark: &PushMark, ns: u64) -> Option<Value> {
    let a = mark.applied?;
    let force = Vector3::from(a.force);
    let n = force.norm();
    if n.is_nan() || n <= 0.0 || !a.point.iter().all(|v| v.is_finite()) {
        return None;
    }
    let dir = force / n;
    let length = (ARROW_M_PER_NS * mark.push.impulse.abs()).max(0.05);
    // The arrow's tail is `length` before the point, its head at the point.
    let tail = Vector3::from(a.point) - dir * length;
    let turn = UnitQuaternion::rotation_between(&Vector3::x(), &dir).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    });
    let p = Isometry3::from_parts(Translation3::from(tail), turn);
    let head = 0.05_f64.min(0.5 * length);
    let arrow = json!({
        "pose": pose(&p),
        "shaft_length": length - head,
        "shaft_diameter": 0.012,
        "head_length": head,
        "head_diameter": 0.03,
        "color": color([0.9, 0.1, 0.1, 1.0]),
    });
    let meta = |k: &str, v: String| json!({ "key": k, "value": v });
    let metadata = vec![
        meta("point", mark.push.point.clone()),
        meta("impulse_ns", format!("{}", mark.push.impulse)),
        meta("force_n", format!("{n}")),
        meta("duration_s", format!("{}", mark.push.duration)),
    ];
    Some(entity(
        &format!("push/{k}"),
        ns,
        &[("arrows", arrow)],
        metadata,
    ))
}

/// The `/scene` message of tick `i` at time `t` (s; `ns` nanoseconds), with the
/// series row `row` of the same tick.
pub fn message(
    scene: &SceneSeries,
    truth: &TruthColumns,
    i: usize,
    t: f64,
    ns: u64,
    row: &[f64],
) -> Value {
    let mut entities = Vec::new();
    let poly = scene.polygon(i);
    if poly.len() >= 2 {
        entities.push(polygon(ns, poly));
    }
    if let Some(cp) = truth.capture_point(row) {
        entities.push(ground_sphere(
            "capture_point",
            ns,
            cp,
            [1.0, 0.55, 0.0, 1.0],
        ));
    }
    if let Some(cop) = truth.cop(row) {
        entities.push(ground_sphere("zmp", ns, cop, [0.85, 0.1, 0.85, 1.0]));
    }
    for (k, mark) in scene.pushes.iter().enumerate() {
        // Half a nanosecond's slack: the push fired at this tick's own time.
        let shown = mark.push.duration.max(PUSH_SHOWN_S);
        if t + 0.5e-9 >= mark.t && t < mark.t + shown {
            entities.extend(push_arrow(k, mark, ns));
        }
    }
    json!({
        "deletions": [{ "timestamp": time(ns), "type": DELETE_ALL, "id": "" }],
        "entities": entities,
    })
}
