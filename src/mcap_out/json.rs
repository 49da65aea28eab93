//! The JSON pieces the Foxglove messages of `run.mcap` are made of: times, numbers,
//! vectors, quaternions, poses and colours, as the Foxglove schemas spell them.

use serde_json::{Value, json};
use upright_core::nalgebra::{Isometry3, UnitQuaternion};

/// A run time `t` (s from the run's start) as MCAP nanoseconds: `round(t · 10⁹)`;
/// negative or non-finite times (never recorded) as 0.
pub fn nanos(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// A time in nanoseconds as a Foxglove `time` (`{sec, nsec}`).
pub fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

/// A zero Foxglove `duration` (an entity's lifetime that never ends).
pub fn forever() -> Value {
    json!({ "sec": 0, "nsec": 0 })
}

/// A number, or `null` for NaN and ±∞ (which JSON cannot hold).
pub fn number(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// A `foxglove.Vector3` / `foxglove.Point3`.
pub fn vector(v: [f64; 3]) -> Value {
    json!({ "x": v[0], "y": v[1], "z": v[2] })
}

/// A `foxglove.Quaternion`.
pub fn quaternion(q: &UnitQuaternion<f64>) -> Value {
    json!({ "x": q.i, "y": q.j, "z": q.k, "w": q.w })
}

/// A `foxglove.Pose`.
pub fn pose(p: &Isometry3<f64>) -> Value {
    json!({
        "position": vector(p.translation.vector.into()),
        "orientation": quaternion(&p.rotation),
    })
}

/// A `foxglove.Color` (each in [0, 1]).
pub fn color(rgba: [f64; 4]) -> Value {
    json!({ "r": rgba[0], "g": rgba[1], "b": rgba[2], "a": rgba[3] })
}

/// Whether every number of an isometry is finite (a pose JSON can hold).
pub fn finite_pose(p: &Isometry3<f64>) -> bool {
    p.translation.vector.iter().all(|x| x.is_finite())
        && p.rotation.coords.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_whole_nanoseconds() {
        assert_eq!(nanos(0.012 * 3.0), 36_000_000);
        assert_eq!(nanos(-1.0), 0);
        assert_eq!(nanos(f64::NAN), 0);
        assert_eq!(time(2_000_000_123), json!({"sec": 2, "nsec": 123}));
    }

    #[test]
    fn non_finite_numbers_are_null() {
        assert_eq!(number(1.5), json!(1.5));
        assert_eq!(number(f64::NAN), Value::Null);
        assert_eq!(number(f64::NEG_INFINITY), Value::Null);
    }
}
