//! Test fixtures shared by the robot crate's integration tests.

/// The OP3 with five-joint legs: its hip yaw joints made fixed in the URDF and left
/// out of the description (which must then not turn).
pub fn five_joint_op3() -> (String, String) {
    use upright_robots::jupp_description::{OP3_RON, OP3_URDF};
    let mut urdf = OP3_URDF.to_string();
    for side in ["l", "r"] {
        let from = format!("<joint name=\"{side}_hip_yaw\" type=\"revolute\">");
        assert!(urdf.contains(&from));
        urdf = urdf.replace(
            &from,
            &format!("<joint name=\"{side}_hip_yaw\" type=\"fixed\">"),
        );
    }
    let ron = OP3_RON
        .replace(
            "        (name: \"l_hip_yaw\", role: LeftLeg(HipYaw)),\n",
            "",
        )
        .replace(
            "        (name: \"r_hip_yaw\", role: RightLeg(HipYaw)),\n",
            "",
        )
        .replace(
            "max_speed: (0.28, 0.094, 1.31),",
            "max_speed: (0.28, 0.094, 0.0), step_yaw: 0.0,",
        );
    assert!(!ron.contains("HipYaw") && ron.contains("step_yaw: 0.0"));
    (ron, urdf)
}
