//! What `upright list` says of a shipped robot: its size, mass and joints.

use crate::jupp_description::JointRole;
use crate::jupp_plugin::Preset;
use crate::{JuppDescription, JuppOptions, JuppRobot, RobotBuildError};

/// A robot's size, mass and joints, as built standing in its gait's posture.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSummary {
    /// The URDF's robot name.
    pub name: String,
    /// Height of its highest collision shape above the ground, standing with the
    /// knees bent as the gait stands, m.
    pub height_m: f64,
    /// Total mass of the URDF's links, kg.
    pub mass_kg: f64,
    /// Joints: leg, arm, trunk and held ones.
    pub joints: JointCount,
    /// The key its attitude models are learned for.
    pub model_key: String,
}

/// Actuated joints by what drives them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JointCount {
    /// Leg joints (the leg IK's), 12.
    pub leg: usize,
    /// Arm joints the gait swings.
    pub arm: usize,
    /// The trunk joint, 0 or 1.
    pub trunk: usize,
    /// Joints holding their rest angle (head, sideways elbows).
    pub held: usize,
}

impl JointCount {
    /// All of them.
    pub fn total(&self) -> usize {
        self.leg + self.arm + self.trunk + self.held
    }

    /// Counts the joints of a description by role.
    pub fn of(desc: &JuppDescription) -> Self {
        let mut c = Self::default();
        for j in &desc.joints {
            match j.role {
                JointRole::LeftLeg(_) | JointRole::RightLeg(_) => c.leg += 1,
                JointRole::LeftArm(_) | JointRole::RightArm(_) => c.arm += 1,
                JointRole::TrunkPitch => c.trunk += 1,
                JointRole::Hold => c.held += 1,
            }
        }
        c
    }
}

/// The summary of the robot a preset builds (noise off; the physics of the default
/// options).
///
/// # Errors
/// The preset's description or URDF does not build.
pub fn summarize(preset: Preset) -> Result<RobotSummary, RobotBuildError> {
    let desc = JuppDescription::parse(preset.ron.0, preset.ron.1)?;
    let urdf = crate::jupp_description::parse_urdf(preset.urdf.0, preset.urdf.1)?;
    let mass_kg = urdf.links.iter().map(|l| l.inertial.mass.value).sum();
    let joints = JointCount::of(&desc);
    let model_key = desc.model_key.clone();
    let robot = JuppRobot::new(
        desc,
        preset.urdf.0,
        preset.urdf.1,
        JuppOptions {
            noise: false,
            ..JuppOptions::default()
        },
    )?;
    let top = robot
        .world()
        .colliders
        .iter()
        .map(|(_, c)| f64::from(c.compute_aabb().maxs.z))
        .fold(f64::NEG_INFINITY, f64::max);
    let sole = (0..2)
        .map(|s| robot.sole_pose(s).translation.vector.z)
        .fold(f64::INFINITY, f64::min);
    Ok(RobotSummary {
        name: upright_core::Robot::info(&robot).name.clone(),
        height_m: top - sole,
        mass_kg,
        joints,
        model_key,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jupp_plugin::{JUPP, OP3};

    #[test]
    fn the_shipped_robots_have_their_published_size_mass_and_joints() {
        let jupp = summarize(JUPP).expect("jupp");
        assert_eq!(jupp.name, "jupp");
        assert_eq!(
            jupp.joints,
            JointCount {
                leg: 12,
                arm: 6,
                trunk: 1,
                held: 0
            }
        );
        assert!((jupp.mass_kg - 2.3).abs() < 0.05, "{}", jupp.mass_kg);
        let op3 = summarize(OP3).expect("op3");
        assert_eq!(op3.name, "op3");
        assert_eq!(op3.joints.total(), 20);
        assert_eq!((op3.joints.trunk, op3.joints.held), (0, 4));
        assert!((op3.mass_kg - 3.15).abs() < 0.01, "{}", op3.mass_kg);
        // 0.51 m with straight legs; the gait stands with the knees bent.
        assert!(
            op3.height_m > 0.45 && op3.height_m < 0.52,
            "{}",
            op3.height_m
        );
    }
}
