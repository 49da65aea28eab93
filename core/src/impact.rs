//! What a fall does to the robot: the impact measures of the judge (ground truth,
//! never shown to plugins).
//!
//! A simulated robot reports, per control tick, the peaks of its physics steps in
//! that tick ([`ImpactSample`], [`crate::Robot::impact`]); the run's judge keeps
//! their peaks over the judged part of the run ([`ImpactJudge`], after the settle
//! time; for an experiment's trial, the trial) and reports them as [`Damage`] in
//! the run's summary and each trial's row. The measures:
//!
//! - **top force and impulse**: the ground contact force on the *top links* (the
//!   trunk link, and the link reaching highest in the standing pose if that is not
//!   the trunk: the OP3's head), summed over their contacts: the largest in one
//!   physics step, N, and the largest impulse within one control tick, N·s (what
//!   hits the trunk's electronics and the head's camera);
//! - **trunk acceleration**: the largest magnitude of the trunk body's specific force
//!   `|a − g|` in one physics step (`a` from the change of its centre's velocity over
//!   the step), m/s²: what an ideal accelerometer in the trunk reads, 9.81 standing,
//!   0 in free fall, large at impact;
//! - **first touch**: the first link other than the feet to touch the ground, and
//!   the speed of its body's centre of mass just before (the step before the
//!   contact), m/s;
//! - **joint torque and speed**: the largest |torque| each joint's servo applies and
//!   the largest |speed| it is driven to, N·m and rad/s, at the ends of the control
//!   ticks (the servo's own command and the joint's measured velocity), reported for
//!   the joint where each is largest and per joint in the summary.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One control tick's impact peaks (module doc). Units: N, N·s, m/s², m/s, N·m,
/// rad/s.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImpactSample {
    /// Largest ground contact force on the top links in one physics step, N.
    pub top_force_n: f64,
    /// Ground contact impulse on the top links over the tick, N·s.
    pub top_impulse_ns: f64,
    /// Largest trunk specific force `|a − g|` in one physics step, m/s².
    pub trunk_accel_m_s2: f64,
    /// A link other than the feet that touched the ground in this tick for the first
    /// time since the robot was built: its name and its speed just before, m/s.
    pub first_touch: Option<(String, f64)>,
    /// |servo torque| of every joint at the tick's end, N·m (the order of
    /// `RobotInfo::joint_names`).
    pub joint_torque_nm: Vec<f64>,
    /// |joint speed| of every joint at the tick's end, rad/s (same order).
    pub joint_speed_rad_s: Vec<f64>,
}

/// The peak of one joint quantity over a run: where it was largest.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointPeak {
    /// The joint (a name of `RobotInfo::joint_names`).
    pub joint: String,
    /// Its value (N·m for torques, rad/s for speeds).
    pub value: f64,
}

/// The impact measures of a run (module doc), over the judged part of it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Damage {
    /// Largest ground contact force on the top links in one physics step, N.
    pub top_peak_force_n: f64,
    /// Largest ground contact impulse on the top links within one control tick, N·s.
    pub top_peak_impulse_ns: f64,
    /// Largest trunk specific force `|a − g|` in one physics step, m/s².
    pub trunk_peak_accel_m_s2: f64,
    /// The first link other than the feet to touch the ground, if one did.
    pub first_touch_link: Option<String>,
    /// Its speed just before, m/s.
    pub first_touch_speed_m_s: Option<f64>,
    /// The largest |servo torque|, and its joint.
    pub peak_joint_torque: Option<JointPeak>,
    /// The largest |joint speed|, and its joint.
    pub peak_joint_speed: Option<JointPeak>,
    /// The largest |servo torque| of every joint, N·m (a single run's summary; an
    /// experiment's trials keep the peak joint only, `peak_joint_torque`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub joint_peak_torque_nm: BTreeMap<String, f64>,
    /// The largest |joint speed| of every joint, rad/s (as `joint_peak_torque_nm`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub joint_peak_speed_rad_s: BTreeMap<String, f64>,
}

/// Keeps the peaks of a run's [`ImpactSample`]s.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImpactJudge {
    seen: bool,
    damage: Damage,
    torque: Vec<f64>,
    speed: Vec<f64>,
}

fn max_into(slot: &mut Vec<f64>, values: &[f64]) {
    if slot.len() < values.len() {
        slot.resize(values.len(), 0.0);
    }
    for (s, &v) in slot.iter_mut().zip(values) {
        // NaN never becomes a peak.
        if v > *s {
            *s = v;
        }
    }
}

fn peak_of(values: &[f64], names: &[String]) -> Option<JointPeak> {
    let (i, &v) = values
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    Some(JointPeak {
        joint: names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("joint {i}")),
        value: v,
    })
}

impl Damage {
    /// Without the per-joint maps (for an experiment's trials, whose journal would
    /// otherwise carry every joint twice per trial).
    pub fn without_joint_maps(mut self) -> Self {
        self.joint_peak_torque_nm.clear();
        self.joint_peak_speed_rad_s.clear();
        self
    }
}

impl ImpactJudge {
    /// Takes one judged tick's sample.
    pub fn observe(&mut self, s: &ImpactSample) {
        self.seen = true;
        let d = &mut self.damage;
        for (peak, v) in [
            (&mut d.top_peak_force_n, s.top_force_n),
            (&mut d.top_peak_impulse_ns, s.top_impulse_ns),
            (&mut d.trunk_peak_accel_m_s2, s.trunk_accel_m_s2),
        ] {
            if v > *peak {
                *peak = v;
            }
        }
        if d.first_touch_link.is_none()
            && let Some((link, speed)) = &s.first_touch
        {
            d.first_touch_link = Some(link.clone());
            d.first_touch_speed_m_s = Some(*speed);
        }
        max_into(&mut self.torque, &s.joint_torque_nm);
        max_into(&mut self.speed, &s.joint_speed_rad_s);
    }

    /// The peaks so far, with the joints named by `joint_names`; `None` if no
    /// sample was observed (a robot without impact measures).
    pub fn damage(&self, joint_names: &[String]) -> Option<Damage> {
        if !self.seen {
            return None;
        }
        let name = |i: usize| {
            joint_names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("joint {i}"))
        };
        let by_joint = |v: &[f64]| v.iter().enumerate().map(|(i, &x)| (name(i), x)).collect();
        Some(Damage {
            peak_joint_torque: peak_of(&self.torque, joint_names),
            peak_joint_speed: peak_of(&self.speed, joint_names),
            joint_peak_torque_nm: by_joint(&self.torque),
            joint_peak_speed_rad_s: by_joint(&self.speed),
            ..self.damage.clone()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(
        force: f64,
        accel: f64,
        touch: Option<(&str, f64)>,
        torque: [f64; 2],
    ) -> ImpactSample {
        ImpactSample {
            top_force_n: force,
            top_impulse_ns: force * 0.012,
            trunk_accel_m_s2: accel,
            first_touch: touch.map(|(l, v)| (l.to_string(), v)),
            joint_torque_nm: torque.to_vec(),
            joint_speed_rad_s: vec![torque[1], torque[0]],
        }
    }

    #[test]
    fn the_judge_keeps_peaks_and_the_first_touch() {
        let names = vec!["knee".to_string(), "hip".to_string()];
        let mut j = ImpactJudge::default();
        assert_eq!(j.damage(&names), None, "nothing observed");
        j.observe(&sample(0.0, 9.81, None, [0.5, 0.1]));
        j.observe(&sample(120.0, 80.0, Some(("trunk", 1.5)), [0.2, 1.7]));
        j.observe(&sample(
            40.0,
            f64::NAN,
            Some(("l_upper_arm", 0.4)),
            [0.9, 0.3],
        ));
        let d = j.damage(&names).expect("observed");
        assert_eq!(d.top_peak_force_n, 120.0);
        assert!((d.top_peak_impulse_ns - 1.44).abs() < 1e-12);
        assert_eq!(d.trunk_peak_accel_m_s2, 80.0, "NaN is no peak");
        assert_eq!(d.first_touch_link.as_deref(), Some("trunk"));
        assert_eq!(d.first_touch_speed_m_s, Some(1.5));
        assert_eq!(
            d.peak_joint_torque,
            Some(JointPeak {
                joint: "hip".into(),
                value: 1.7
            })
        );
        assert_eq!(d.joint_peak_torque_nm["knee"], 0.9);
        assert_eq!(
            d.peak_joint_speed.map(|p| p.joint),
            Some("knee".to_string())
        );
    }
}
