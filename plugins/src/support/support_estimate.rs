//! The support polygon as the robot itself can estimate it: sole poses from forward
//! kinematics of the measured joint angles, turned into the gravity-aligned ground
//! frame H by the attitude estimate ([`crate::ground_frame`]), the soles in contact,
//! and the convex hull of the parts of those soles that touch the ground.
//!
//! Contact, in this order:
//! 1. with foot force sensors, a sole is in contact when its normal force is at least
//!    `max(contact_force, contact_fraction · (F_left + F_right))`;
//! 2. without them (or when neither sole passes that test, e.g. in the air or lying
//!    on the ground), the soles whose lowest corner is within `ground_tolerance` of
//!    the lowest corner of both soles (docs/method.md §5: "the part of each sole closer
//!    than 1 cm to the ground").
//!
//! The supporting part of a sole in contact is the part of its rectangle at most
//! `ground_tolerance` above the ground. The ground height is the lowest corner of the
//! soles in contact; with force sensors each sole is measured from its own lowest
//! corner instead, so that a small attitude or kinematic error (which tilts the
//! estimated soles against each other) does not drop a loaded sole.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, FootForceReading, SoleGeometry};

use crate::support_polygon::{
    MAX_POINTS, SupportPolygon, corners_lowest_z, corners_part_below, sole_corners,
};

/// How the support polygon is estimated (part of the `zmp` and `capture_point`
/// configs, as `support: (...)`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupportConfig {
    /// Smallest normal force of a sole in contact, N (default 1.0; Jupp weighs 22.6 N).
    pub contact_force: f64,
    /// Smallest share of the total normal force of a sole in contact, in [0, 0.5]
    /// (default 0.05).
    pub contact_fraction: f64,
    /// Height above the ground up to which a sole's part counts as support, m
    /// (default 0.01, the paper's 1 cm).
    pub ground_tolerance: f64,
    /// Use the foot force sensors for contact when the robot has them (default true);
    /// false uses the geometric test alone.
    pub use_foot_sensors: bool,
}

impl Default for SupportConfig {
    fn default() -> Self {
        Self {
            contact_force: 1.0,
            contact_fraction: 0.05,
            ground_tolerance: 0.01,
            use_foot_sensors: true,
        }
    }
}

impl SupportConfig {
    /// Range checks; `prefix` is prepended to field names (e.g. `"support."`).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate_with_prefix(&self, prefix: &str) -> Result<(), FieldError> {
        check::non_negative(&format!("{prefix}contact_force"), self.contact_force)?;
        check::in_range(
            &format!("{prefix}contact_fraction"),
            self.contact_fraction,
            0.0,
            0.5,
        )?;
        check::positive(&format!("{prefix}ground_tolerance"), self.ground_tolerance)
    }
}

/// How contact was decided this tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ContactSource {
    /// From the foot force sensors.
    Force,
    /// Geometrically (lowest sole); also the fallback when no sole carries force.
    #[default]
    Geometry,
}

/// The estimated support of one tick, in the ground frame H.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SupportEstimate {
    /// Convex hull of the supporting sole parts, counter-clockwise, m (x, y in H).
    pub polygon: SupportPolygon,
    /// Height of the ground plane in H (the lowest corner of the soles in contact),
    /// m; negative, since H's origin is the trunk.
    pub ground_z: f64,
    /// Which soles `[left, right]` are in contact.
    pub contact: [bool; 2],
    /// Share of the support carried by each sole (sums to 1 over the soles in
    /// contact): normal-force shares with force sensing; otherwise falling linearly
    /// from 1 for a sole on the ground to 0 for one `ground_tolerance` above it.
    pub weights: [f64; 2],
    /// How contact was decided.
    pub source: ContactSource,
}

impl SupportEstimate {
    /// Contact as a signal: bit 0 left, bit 1 right, +4 when decided geometrically.
    pub fn contact_code(&self) -> f64 {
        let mut c = 0.0;
        if self.contact[0] {
            c += 1.0;
        }
        if self.contact[1] {
            c += 2.0;
        }
        if self.source == ContactSource::Geometry {
            c += 4.0;
        }
        c
    }
}

/// Estimates the support from the soles' poses in H (`[left, right]`), the sole size
/// and the foot force readings (if the robot has them). Returns `None` if a pose or
/// reading needed is not finite. Allocation-free and a pure function of its
/// arguments; [`crate::ground_support::with_ground_support`] shares it, with the
/// ground frame and the soles in H, for the ZMP and capture-point indicators of one
/// tick.
pub fn estimate_support(
    soles: &[Isometry3<f64>; 2],
    sole: SoleGeometry,
    feet: Option<&[FootForceReading; 2]>,
    cfg: &SupportConfig,
) -> Option<SupportEstimate> {
    let (l, w) = (sole.length, sole.width);
    let finite = |s: &Isometry3<f64>| {
        s.translation.vector.iter().all(|v| v.is_finite())
            && s.rotation.coords.iter().all(|v| v.is_finite())
    };
    if !(finite(&soles[0]) && finite(&soles[1])) {
        return None;
    }
    let corners = [sole_corners(&soles[0], l, w), sole_corners(&soles[1], l, w)];
    let low = [corners_lowest_z(&corners[0]), corners_lowest_z(&corners[1])];
    if !low.iter().all(|z| z.is_finite()) {
        return None;
    }
    let mut est = SupportEstimate::default();
    if let (true, Some(f)) = (cfg.use_foot_sensors, feet) {
        let force = [f[0].normal_force, f[1].normal_force];
        if force.iter().all(|x| x.is_finite()) {
            let force = force.map(|x| x.max(0.0));
            let total = force[0] + force[1];
            let min = cfg.contact_force.max(cfg.contact_fraction * total);
            let contact = force.map(|x| x > 0.0 && x >= min);
            if contact[0] || contact[1] {
                est.source = ContactSource::Force;
                est.contact = contact;
                let carried: f64 = (0..2).filter(|&i| contact[i]).map(|i| force[i]).sum();
                for i in 0..2 {
                    est.weights[i] = if contact[i] { force[i] / carried } else { 0.0 };
                }
            }
        }
    }
    if est.source == ContactSource::Force {
        est.ground_z = (0..2)
            .filter(|&i| est.contact[i])
            .map(|i| low[i])
            .fold(f64::INFINITY, f64::min);
    } else {
        est.source = ContactSource::Geometry;
        est.ground_z = low[0].min(low[1]);
        est.contact = low.map(|z| z <= est.ground_z + cfg.ground_tolerance);
        // Without load sensing, a sole's share falls linearly with its clearance:
        // 1 on the ground, 0 at the tolerance, so that a swing sole hovering just
        // above the ground counts for the polygon but barely for the stance.
        let clear = low.map(|z| (1.0 - (z - est.ground_z) / cfg.ground_tolerance).max(0.0));
        let sum = clear[0] + clear[1];
        est.weights = clear.map(|c| c / sum);
    }
    let mut pts = [[0.0; 2]; MAX_POINTS];
    let mut n = 0;
    for i in 0..2 {
        if est.contact[i] {
            let base = if est.source == ContactSource::Force {
                low[i]
            } else {
                est.ground_z
            };
            corners_part_below(&corners[i], base + cfg.ground_tolerance, &mut pts, &mut n);
        }
    }
    est.polygon = SupportPolygon::hull(&pts[..n]);
    Some(est)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// A 10 × 6 cm sole.
    pub(crate) const SOLE: SoleGeometry = SoleGeometry {
        length: 0.10,
        width: 0.06,
    };

    /// A sole pose at (x, y, z), m, pitched by `pitch`, rad.
    pub(crate) fn sole_at(x: f64, y: f64, z: f64, pitch: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(0.0, pitch, 0.0),
        )
    }

    fn force(n: f64) -> FootForceReading {
        FootForceReading {
            normal_force: n,
            ..FootForceReading::default()
        }
    }

    #[test]
    fn force_sensors_decide_contact() {
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.0, -0.05, -0.3, 0.0),
        ];
        let cfg = SupportConfig::default();
        // Both loaded: double support.
        let e = estimate_support(&soles, SOLE, Some(&[force(10.0), force(12.0)]), &cfg)
            .expect("finite");
        assert_eq!(e.contact, [true, true]);
        assert_eq!(e.source, ContactSource::Force);
        assert!((e.weights[0] - 10.0 / 22.0).abs() < 1e-12);
        assert!((e.polygon.area() - 0.10 * 0.16).abs() < 1e-12);
        assert!((e.ground_z + 0.3).abs() < 1e-12);
        // The right sole touches but carries less than 5% of the weight: single support
        // even though both soles are flat on the ground geometrically.
        let e =
            estimate_support(&soles, SOLE, Some(&[force(22.0), force(0.5)]), &cfg).expect("finite");
        assert_eq!(e.contact, [true, false]);
        assert!((e.polygon.area() - 0.10 * 0.06).abs() < 1e-12);
        assert_eq!(e.contact_code(), 1.0);
        // Nothing loaded (in the air): fall back to geometry.
        let e =
            estimate_support(&soles, SOLE, Some(&[force(0.0), force(0.0)]), &cfg).expect("finite");
        assert_eq!(e.source, ContactSource::Geometry);
        assert_eq!(e.contact, [true, true]);
        assert_eq!(e.contact_code(), 7.0);
    }

    #[test]
    fn geometry_picks_the_lowest_sole_within_the_tolerance() {
        let cfg = SupportConfig {
            use_foot_sensors: false,
            ..SupportConfig::default()
        };
        // Right foot lifted 2 cm: single support on the left.
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.05, -0.05, -0.28, 0.0),
        ];
        let e =
            estimate_support(&soles, SOLE, Some(&[force(0.0), force(20.0)]), &cfg).expect("finite");
        assert_eq!(
            e.contact,
            [true, false],
            "sensors are ignored when switched off"
        );
        assert_eq!(e.weights, [1.0, 0.0]);
        // Right foot 5 mm up: both count for the polygon, the right one at half weight.
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.05, -0.05, -0.295, 0.0),
        ];
        let e = estimate_support(&soles, SOLE, None, &cfg).expect("finite");
        assert_eq!(e.contact, [true, true]);
        assert!((e.weights[0] - 2.0 / 3.0).abs() < 1e-9, "{:?}", e.weights);
        // Both flat on the ground: equal shares.
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.05, -0.05, -0.3, 0.0),
        ];
        let e = estimate_support(&soles, SOLE, None, &cfg).expect("finite");
        assert_eq!(e.weights, [0.5, 0.5]);
        // Left foot rolled onto its toe: only its front part supports.
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.4),
            sole_at(0.0, -0.05, -0.2, 0.0),
        ];
        let e = estimate_support(&soles, SOLE, None, &cfg).expect("finite");
        assert_eq!(e.contact, [true, false]);
        let max_back = e
            .polygon
            .vertices()
            .iter()
            .map(|p| p[0])
            .fold(f64::INFINITY, f64::min);
        assert!(max_back > 0.0, "heel is up: {:?}", e.polygon);
    }

    #[test]
    fn garbage_gives_none_or_ignores_bad_forces() {
        let cfg = SupportConfig::default();
        let bad = [
            sole_at(f64::NAN, 0.0, 0.0, 0.0),
            sole_at(0.0, 0.0, 0.0, 0.0),
        ];
        assert!(estimate_support(&bad, SOLE, None, &cfg).is_none());
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.0, -0.05, -0.3, 0.0),
        ];
        let e = estimate_support(&soles, SOLE, Some(&[force(f64::NAN), force(3.0)]), &cfg)
            .expect("finite poses");
        assert_eq!(e.source, ContactSource::Geometry);
        let e = estimate_support(&soles, SOLE, Some(&[force(-5.0), force(3.0)]), &cfg)
            .expect("finite poses");
        assert_eq!(e.contact, [false, true], "negative force is no contact");
    }

    #[test]
    fn config_checks_name_the_field() {
        let c = SupportConfig {
            contact_fraction: 0.7,
            ..SupportConfig::default()
        };
        let e = c
            .validate_with_prefix("support.")
            .expect_err("out of range");
        assert_eq!(e.field, "support.contact_fraction");
        assert_eq!(e.value, "0.7");
        let c = SupportConfig {
            ground_tolerance: 0.0,
            ..SupportConfig::default()
        };
        assert_eq!(
            c.validate_with_prefix("").expect_err("zero").field,
            "ground_tolerance"
        );
    }
}
