//! Ground-truth helpers: attitude relative to gravity, the support polygon.
//!
//! Attitude: with `u` the world's up vector expressed in the trunk frame,
//! pitch = asin(−uₓ) (positive leaning forward), roll = atan2(u_y, u_z) (positive
//! leaning right), tilt = acos(u_z), the angle between trunk z and vertical. These are
//! the angles an ideal accelerometer at rest would give (`readings.rs` signs).

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

/// Roll, pitch and tilt (rad) of a trunk with world orientation `q`.
pub fn attitude(q: &UnitQuaternion<f64>) -> (f64, f64, f64) {
    let up = q.inverse() * Vector3::z();
    let pitch = (-up.x).clamp(-1.0, 1.0).asin();
    let roll = up.y.atan2(up.z);
    let tilt = up.z.clamp(-1.0, 1.0).acos();
    (roll, pitch, tilt)
}

/// The part of a rectangular sole (sole frame pose `sole`, `length` × `width`) closer
/// than `margin` to the ground plane z = 0, projected onto the ground: the polygon of
/// the rectangle clipped by z ≤ margin. Appends its vertices to `out`.
pub fn sole_support_part(
    sole: &Isometry3<f64>,
    length: f64,
    width: f64,
    margin: f64,
    out: &mut Vec<[f64; 2]>,
) {
    let (hx, hy) = (length / 2.0, width / 2.0);
    let corners =
        [(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)].map(|(x, y)| sole * Point3::new(x, y, 0.0));
    for i in 0..4 {
        let a = corners[i];
        let b = corners[(i + 1) % 4];
        let (ina, inb) = (a.z <= margin, b.z <= margin);
        if ina {
            out.push([a.x, a.y]);
        }
        if ina != inb {
            let t = (margin - a.z) / (b.z - a.z);
            out.push([a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)]);
        }
    }
}

/// Convex hull of points, counter-clockwise, no repeated first point (Andrew's
/// monotone chain). Fewer than 3 distinct points are returned as they are.
pub fn convex_hull(points: &mut [[f64; 2]]) -> Vec<[f64; 2]> {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for p in points.iter() {
        if pts.last() != Some(p) {
            pts.push(*p);
        }
    }
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for &p in &pts {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attitude_signs_follow_readings_convention() {
        // Leaning forward: rotation about +y.
        let (r, p, t) = attitude(&UnitQuaternion::from_euler_angles(0.0, 0.2, 0.0));
        assert!(r.abs() < 1e-12 && (p - 0.2).abs() < 1e-12 && (t - 0.2).abs() < 1e-12);
        // Leaning right: rotation about +x (left side up).
        let (r, p, _) = attitude(&UnitQuaternion::from_euler_angles(0.1, 0.0, 0.0));
        assert!((r - 0.1).abs() < 1e-12 && p.abs() < 1e-12);
    }

    #[test]
    fn hull_of_two_flat_soles_is_counter_clockwise() {
        let mut pts = Vec::new();
        for y in [0.05, -0.05] {
            sole_support_part(
                &Isometry3::translation(0.0, y, 0.0),
                0.1,
                0.06,
                0.01,
                &mut pts,
            );
        }
        let h = convex_hull(&mut pts);
        assert_eq!(h.len(), 4);
        let area: f64 = (0..h.len())
            .map(|i| {
                let (a, b) = (h[i], h[(i + 1) % h.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 0.1 * 0.16).abs() < 1e-12, "{area}");
    }

    #[test]
    fn lifted_heel_keeps_only_the_toe_part() {
        // Sole pitched toes-down by 0.3 rad about its centre: the heel is ~1.5 cm up.
        let sole = Isometry3::from_parts(
            nalgebra::Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.3, 0.0),
        );
        let mut pts = Vec::new();
        sole_support_part(&sole, 0.1, 0.06, 0.01, &mut pts);
        let min_x = pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        assert!(min_x > -0.04 && min_x < -0.02, "{min_x}");
    }
}
