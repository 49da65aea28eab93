//! The support polygon: a small convex polygon on the ground plane, the convex hull of
//! the parts of the soles that touch the ground, and the signed distance of a point to
//! its border (positive inside).
//!
//! Everything here is plain geometry in some horizontal frame (x, y in m); which frame
//! is up to the caller (the estimators use the gravity-aligned frame of
//! [`crate::ground_frame::GroundFrame`], the oracle the world frame).
//!
//! The polygon has a fixed capacity ([`MAX_POINTS`] vertices) and is built without
//! allocating, so it can be rebuilt every control tick. The hull is Andrew's monotone
//! chain; the tests check it against parry3d's `convex_hull2_idx` (which allocates and
//! works in `f32`, so it is the reference rather than the implementation).

use nalgebra::{Isometry3, Point3};

/// Most points a polygon or a hull input can hold: two soles, each a rectangle
/// clipped by a plane (at most 5 vertices), with room to spare.
pub const MAX_POINTS: usize = 16;

/// A convex polygon on the ground plane, counter-clockwise, without a repeated first
/// vertex. It may be degenerate: empty (nothing touches the ground), one point, or a
/// segment (e.g. a sole standing on an edge).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportPolygon {
    pts: [[f64; 2]; MAX_POINTS],
    len: usize,
}

impl Default for SupportPolygon {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// z of the cross product `(a − o) × (b − o)`: > 0 when `o → a → b` turns left.
fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Distance of `p` to the segment `a`–`b`, m.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ex, ey) = offset_from_segment(p, a, b);
    ex.hypot(ey)
}

/// Squared distance from `p` to the segment `a`–`b`, m² (a square root fewer per edge
/// when only the nearest edge matters).
fn segment_distance_squared(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ex, ey) = offset_from_segment(p, a, b);
    ex * ex + ey * ey
}

/// `p` minus its nearest point on the segment `a`–`b`, m.
fn offset_from_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)
}

impl SupportPolygon {
    /// The empty polygon.
    pub const EMPTY: Self = Self {
        pts: [[0.0; 2]; MAX_POINTS],
        len: 0,
    };

    /// Convex hull of `points` (any order, at most [`MAX_POINTS`] are used; points
    /// with a non-finite coordinate are skipped). Collinear and repeated points are
    /// dropped, so a hull of collinear points is a segment.
    pub fn hull(points: &[[f64; 2]]) -> Self {
        let mut buf = [[0.0; 2]; MAX_POINTS];
        let mut n = 0;
        for p in points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            if n == MAX_POINTS {
                break;
            }
            buf[n] = *p;
            n += 1;
        }
        let pts = &mut buf[..n];
        pts.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        // Remove exact duplicates.
        let mut m = 0;
        for i in 0..n {
            if m == 0 || pts[i] != pts[m - 1] {
                pts[m] = pts[i];
                m += 1;
            }
        }
        let pts = &buf[..m];
        let mut out = Self::EMPTY;
        if m <= 2 {
            out.pts[..m].copy_from_slice(pts);
            out.len = m;
            return out;
        }
        // Monotone chain: lower hull then upper hull; the hull has at most m + 1
        // entries while it is built (the first point is pushed again at the end).
        let mut hull = [[0.0; 2]; MAX_POINTS + 1];
        let mut k = 0;
        for &p in pts {
            while k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0 {
                k -= 1;
            }
            hull[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in pts.iter().rev().skip(1) {
            while k >= lower && cross(hull[k - 2], hull[k - 1], p) <= 0.0 {
                k -= 1;
            }
            hull[k] = p;
            k += 1;
        }
        k -= 1; // the first point again
        let k = k.min(MAX_POINTS);
        out.pts[..k].copy_from_slice(&hull[..k]);
        out.len = k;
        out
    }

    /// The vertices, counter-clockwise, m.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.pts[..self.len]
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if nothing supports the robot.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Area, m² (0 for fewer than three vertices).
    pub fn area(&self) -> f64 {
        if self.len < 3 {
            return 0.0;
        }
        let v = self.vertices();
        (0..v.len())
            .map(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            / 2.0
    }

    /// Centroid of the vertices (not of the area), m; `None` if empty.
    pub fn vertex_mean(&self) -> Option<[f64; 2]> {
        (self.len > 0).then(|| {
            let n = self.len as f64;
            let s = self
                .vertices()
                .iter()
                .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
            [s[0] / n, s[1] / n]
        })
    }

    /// Signed distance of `p` to the polygon's border, m: positive inside (the
    /// distance to the nearest edge), zero on the border, negative outside (minus the
    /// distance to the polygon). A point, a segment or an empty polygon has no
    /// inside: the distance is never positive there, and it is −∞ for the empty
    /// polygon. A non-finite `p` gives NaN.
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return f64::NAN;
        }
        let v = self.vertices();
        match v.len() {
            0 => f64::NEG_INFINITY,
            1 => -(p[0] - v[0][0]).hypot(p[1] - v[0][1]),
            2 => -segment_distance(p, v[0], v[1]),
            n => {
                let mut inside = true;
                let mut d2 = f64::INFINITY;
                for i in 0..n {
                    let (a, b) = (v[i], v[(i + 1) % n]);
                    if cross(a, b, p) < 0.0 {
                        inside = false;
                    }
                    d2 = d2.min(segment_distance_squared(p, a, b));
                }
                let d = if d2.is_finite() {
                    d2.sqrt()
                } else {
                    // The square overflowed (p ≥ 1e154 m away): the exact way.
                    (0..n)
                        .map(|i| segment_distance(p, v[i], v[(i + 1) % n]))
                        .fold(f64::INFINITY, f64::min)
                };
                if inside { d } else { -d }
            }
        }
    }
}

/// The part of a rectangular sole (`length` × `width`, m, centred on its sole frame)
/// whose points lie at most `max_z` high, projected onto the ground plane: the
/// rectangle clipped by the half-space z ≤ `max_z`. `sole` is the sole frame's pose
/// in a frame with z up. Appends the clipped polygon's vertices (x, y) to
/// `out[*n..]`, at most 5 of them, and advances `*n`; stops at the end of `out`.
pub fn sole_part_below(
    sole: &Isometry3<f64>,
    length: f64,
    width: f64,
    max_z: f64,
    out: &mut [[f64; 2]],
    n: &mut usize,
) {
    corners_part_below(&sole_corners(sole, length, width), max_z, out, n);
}

/// [`sole_part_below`] from the sole's corners ([`sole_corners`]), for a caller that
/// has them already.
pub fn corners_part_below(
    corners: &[Point3<f64>; 4],
    max_z: f64,
    out: &mut [[f64; 2]],
    n: &mut usize,
) {
    let mut push = |p: [f64; 2], n: &mut usize| {
        if *n < out.len() {
            out[*n] = p;
            *n += 1;
        }
    };
    for i in 0..4 {
        let a = corners[i];
        let b = corners[(i + 1) % 4];
        let (ina, inb) = (a.z <= max_z, b.z <= max_z);
        if ina {
            push([a.x, a.y], n);
        }
        if ina != inb {
            let t = (max_z - a.z) / (b.z - a.z);
            push([a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)], n);
        }
    }
}

/// The four corners of a rectangular sole, counter-clockwise seen from above the
/// sole (front-left, rear-left, rear-right, front-right), in the frame of `sole`'s
/// pose.
pub fn sole_corners(sole: &Isometry3<f64>, length: f64, width: f64) -> [Point3<f64>; 4] {
    let (hx, hy) = (length / 2.0, width / 2.0);
    [(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)].map(|(x, y)| sole * Point3::new(x, y, 0.0))
}

/// Height of the lowest corner of a rectangular sole, m.
pub fn sole_lowest_z(sole: &Isometry3<f64>, length: f64, width: f64) -> f64 {
    corners_lowest_z(&sole_corners(sole, length, width))
}

/// Height of the lowest of `corners`, m.
pub fn corners_lowest_z(corners: &[Point3<f64>; 4]) -> f64 {
    corners.iter().map(|c| c.z).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    const L: f64 = 0.10;
    const W: f64 = 0.06;

    fn square() -> SupportPolygon {
        SupportPolygon::hull(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    }

    fn sole_at(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        )
    }

    fn hull_of_soles(soles: &[Isometry3<f64>], max_z: f64) -> SupportPolygon {
        let mut pts = [[0.0; 2]; MAX_POINTS];
        let mut n = 0;
        for s in soles {
            sole_part_below(s, L, W, max_z, &mut pts, &mut n);
        }
        SupportPolygon::hull(&pts[..n])
    }

    #[test]
    fn distance_inside_outside_and_on_the_border() {
        let sq = square();
        assert_eq!(sq.len(), 4);
        assert!(
            (sq.area() - 1.0).abs() < 1e-12,
            "counter-clockwise: positive area"
        );
        // Inside: distance to the nearest edge.
        assert!((sq.signed_distance([0.5, 0.5]) - 0.5).abs() < 1e-12);
        assert!((sq.signed_distance([0.9, 0.5]) - 0.1).abs() < 1e-12);
        assert!((sq.signed_distance([0.2, 0.05]) - 0.05).abs() < 1e-12);
        // On the border and at a vertex: zero.
        assert!(sq.signed_distance([1.0, 0.3]).abs() < 1e-12);
        assert!(sq.signed_distance([0.0, 0.0]).abs() < 1e-12);
        // Outside next to an edge: minus the perpendicular distance.
        assert!((sq.signed_distance([1.25, 0.5]) + 0.25).abs() < 1e-12);
        assert!((sq.signed_distance([0.5, -0.1]) + 0.1).abs() < 1e-12);
        // Outside beyond a corner: minus the distance to the corner.
        assert!((sq.signed_distance([2.0, 2.0]) + 2f64.sqrt()).abs() < 1e-12);
        // Garbage.
        assert!(sq.signed_distance([f64::NAN, 0.0]).is_nan());
        assert!(sq.signed_distance([f64::INFINITY, 0.0]).is_nan());
    }

    #[test]
    fn degenerate_polygons_have_no_inside() {
        assert_eq!(
            SupportPolygon::EMPTY.signed_distance([0.0, 0.0]),
            f64::NEG_INFINITY
        );
        let point = SupportPolygon::hull(&[[1.0, 1.0], [1.0, 1.0]]);
        assert_eq!(point.len(), 1);
        assert!((point.signed_distance([1.0, 2.0]) + 1.0).abs() < 1e-12);
        let seg = SupportPolygon::hull(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]);
        assert_eq!(seg.len(), 2, "collinear points give a segment: {seg:?}");
        assert!((seg.signed_distance([1.0, 0.5]) + 0.5).abs() < 1e-12);
        assert!(seg.signed_distance([1.0, 0.0]).abs() < 1e-12);
        assert!((seg.signed_distance([3.0, 0.0]) + 1.0).abs() < 1e-12);
        // NaN points are skipped rather than poisoning the hull.
        let h = SupportPolygon::hull(&[[f64::NAN, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        assert_eq!(h.len(), 3);
    }

    #[test]
    fn hull_of_one_flat_sole_is_its_rectangle() {
        let h = hull_of_soles(&[sole_at(0.02, 0.05, 0.0, 0.0, 0.0, 0.0)], 0.01);
        assert_eq!(h.len(), 4);
        assert!((h.area() - L * W).abs() < 1e-12);
        // Centre of the sole: 3 cm from the long edges.
        assert!((h.signed_distance([0.02, 0.05]) - W / 2.0).abs() < 1e-12);
        // 1 cm in front of the toe.
        assert!((h.signed_distance([0.02 + L / 2.0 + 0.01, 0.05]) + 0.01).abs() < 1e-12);
    }

    #[test]
    fn hull_of_two_soles_spans_the_gap_between_them() {
        // Feet side by side, 10 cm apart (centre to centre), the left one 4 cm ahead.
        let h = hull_of_soles(
            &[
                sole_at(0.04, 0.05, 0.0, 0.0, 0.0, 0.0),
                sole_at(0.0, -0.05, 0.0, 0.0, 0.0, 0.0),
            ],
            0.01,
        );
        // Hull: the 8 corners minus the two inner ones hidden by the offset = 6.
        assert_eq!(h.len(), 6, "{h:?}");
        // Area: the bounding box (x from -0.05 to 0.09, y from -0.08 to 0.08) minus
        // the two corner triangles cut off by the slanted edges (legs 0.04 and 0.10).
        let expected = 0.14 * 0.16 - 2.0 * (0.5 * 0.04 * 0.10);
        assert!(
            (h.area() - expected).abs() < 1e-12,
            "{} vs {expected}",
            h.area()
        );
        // The midpoint between the feet is inside; nearest are the slanted edges, at
        // |(0.04, 0.10) × (-0.03, 0.08)| / |(0.04, 0.10)| = 0.0062 / 0.1077.
        let d = h.signed_distance([0.02, 0.0]);
        assert!((d - 0.0062 / 0.04f64.hypot(0.10)).abs() < 1e-12, "{d}");
        // A point beside the left foot is outside.
        assert!((h.signed_distance([0.04, 0.09]) + 0.01).abs() < 1e-12);
    }

    #[test]
    fn rotated_and_tilted_soles() {
        // A sole turned 90° about z: its long axis lies along y.
        let h = hull_of_soles(
            &[sole_at(
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                std::f64::consts::FRAC_PI_2,
            )],
            0.01,
        );
        assert!((h.area() - L * W).abs() < 1e-12);
        assert!((h.signed_distance([0.0, 0.045]) - 0.005).abs() < 1e-12);
        assert!((h.signed_distance([0.035, 0.0]) + 0.005).abs() < 1e-12);
        // A sole turned 30°: the hull is still its rectangle.
        let h = hull_of_soles(
            &[sole_at(
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                std::f64::consts::FRAC_PI_6,
            )],
            0.01,
        );
        assert_eq!(h.len(), 4);
        assert!((h.area() - L * W).abs() < 1e-12);
        // Toes down by 0.3 rad about the sole centre: the toe corners sit 1.48 cm
        // below the centre, the heel 1.48 cm above. Clipped 1 cm above the lowest
        // corner, only the front part of the sole remains.
        let s = sole_at(0.0, 0.0, 0.0, 0.0, 0.3, 0.0);
        let low = sole_lowest_z(&s, L, W);
        assert!((low + 0.05 * 0.3f64.sin()).abs() < 1e-12);
        let h = hull_of_soles(&[s], low + 0.01);
        let xs: Vec<f64> = h.vertices().iter().map(|p| p[0]).collect();
        let min_x = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let max_x = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // x of the clip line: (0.05 − 0.01 / sin 0.3) · cos 0.3.
        let clip = (0.05 - 0.01 / 0.3f64.sin()) * 0.3f64.cos();
        assert!((min_x - clip).abs() < 1e-9, "{min_x} vs {clip}");
        assert!((max_x - 0.05 * 0.3f64.cos()).abs() < 1e-12);
        // A sole entirely above the clip height contributes nothing.
        let h = hull_of_soles(&[sole_at(0.0, 0.0, 0.05, 0.0, 0.0, 0.0)], 0.01);
        assert!(h.is_empty());
        // A sole rolled onto its edge (90°) contributes a segment.
        let s = sole_at(0.0, 0.0, W / 2.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let h = hull_of_soles(&[s], sole_lowest_z(&s, L, W));
        assert_eq!(h.len(), 2, "{h:?}");
    }

    #[test]
    fn hull_agrees_with_parry() {
        // parry3d keeps its 2-D hull crate-private in 3-D builds, so the reference is
        // its 3-D hull of the prism over the points (z = 0 and z = 1): its vertices
        // at z = 0 are the 2-D hull. parry is f32: compare with a tolerance.
        // Deterministic pseudo-random point clouds from an LCG.
        let mut seed: u64 = 12345;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 0.2 - 0.1
        };
        for _ in 0..200 {
            let n = 3 + ((rnd() + 0.1) * 70.0) as usize % 14;
            let pts: Vec<[f64; 2]> = (0..n).map(|_| [rnd(), rnd()]).collect();
            let ours = SupportPolygon::hull(&pts);
            let prism: Vec<parry3d::math::Vector3> = pts
                .iter()
                .flat_map(|p| {
                    [0.0f32, 1.0].map(|z| parry3d::math::Vector3::new(p[0] as f32, p[1] as f32, z))
                })
                .collect();
            let (verts, _) = parry3d::transformation::convex_hull(&prism);
            let bottom: Vec<[f64; 2]> = verts
                .iter()
                .filter(|v| v.z.abs() < 1e-3)
                .map(|v| [f64::from(v.x), f64::from(v.y)])
                .collect();
            assert_eq!(
                ours.len(),
                bottom.len(),
                "{pts:?}\nours {ours:?}\nparry {bottom:?}"
            );
            for q in &bottom {
                assert!(
                    ours.vertices()
                        .iter()
                        .any(|v| (v[0] - q[0]).abs() < 1e-6 && (v[1] - q[1]).abs() < 1e-6),
                    "parry's hull vertex {q:?} missing from {ours:?}"
                );
            }
            assert!(ours.area() > 0.0);
            for p in &pts {
                assert!(
                    ours.signed_distance(*p) >= -1e-12,
                    "input points lie inside"
                );
            }
        }
    }

    /// Far away points still get a finite distance (the squared distance overflows
    /// there) equal to the exact one.
    #[test]
    fn distance_of_far_points_is_finite() {
        let square = SupportPolygon::hull(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        for p in [[1e200, 0.5], [-3e300, 2e300], [0.5, 1e160]] {
            let d = square.signed_distance(p);
            assert!(d.is_finite() && d < 0.0, "{p:?}: {d}");
        }
        assert_eq!(square.signed_distance([3.0, 0.5]), -2.0);
        assert_eq!(square.signed_distance([0.5, 0.25]), 0.25);
    }
}
