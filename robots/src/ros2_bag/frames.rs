//! The one place where ROS conventions become upright's: IMU axes and units.

use upright_core::ImuReading;

use super::config::ImuAxes;
use super::msgs::Vector3;
use nalgebra::UnitQuaternion;

/// `v` turned by `q`.
fn turn(q: &UnitQuaternion<f64>, v: Vector3) -> Vector3 {
    let t = q * nalgebra::Vector3::new(v.x, v.y, v.z);
    Vector3 {
        x: t.x,
        y: t.y,
        z: t.z,
    }
}

/// Converts a `sensor_msgs/msg/Imu`'s angular velocity and linear acceleration to
/// upright's [`ImuReading`].
///
/// **This is the identity on the values**, because the conventions agree:
///
/// - Frames: ROS REP 103 body frames are x forward, y left, z up, and REP 145 reports
///   IMU data in the sensor's frame; upright's trunk frame is the same (x forward,
///   y left, z up). A sensor mounted turned against the trunk is turned back by
///   `mount` (the IMU frame's orientation in the trunk frame,
///   `Ros2BagConfig::imu_mount_rpy`): trunk vector = `mount` · IMU vector, for the
///   rates and the accelerations alike (a rigid mount; a mount away from the trunk
///   frame's origin adds lever-arm accelerations that are not removed).
/// - Rates: ROS gives the angular velocity in rad/s about x, y, z, right-handed;
///   upright's `gyro_roll`, `gyro_pitch`, `gyro_yaw` are rad/s about trunk x, y, z
///   with the same signs (roll positive: left side up; pitch positive: leaning
///   forward; yaw positive: turning left).
/// - Accelerations: ROS `linear_acceleration` is m/s² and includes gravity (+9.81 on z
///   for a sensor at rest, upright: REP 145), which is upright's specific force.
///
/// `axes` drops the axes the robot's sensor does not have (a dual-axis sensor's
/// driver publishes 0 there): `accel_z` and `gyro_yaw` are then `None`.
pub fn imu_to_trunk(
    angular_velocity: Vector3,
    linear_acceleration: Vector3,
    axes: ImuAxes,
    mount: Option<&UnitQuaternion<f64>>,
) -> ImuReading {
    let (angular_velocity, linear_acceleration) = match mount {
        None => (angular_velocity, linear_acceleration),
        Some(q) => (turn(q, angular_velocity), turn(q, linear_acceleration)),
    };
    ImuReading {
        accel_x: linear_acceleration.x,
        accel_y: linear_acceleration.y,
        accel_z: axes.accel_z.then_some(linear_acceleration.z),
        gyro_roll: angular_velocity.x,
        gyro_pitch: angular_velocity.y,
        gyro_yaw: axes.gyro_yaw.then_some(angular_velocity.z),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rep103_axes_are_the_trunk_axes() {
        // Standing upright, leaning forward (pitch rate > 0) and turning left.
        let w = Vector3 {
            x: 0.1,
            y: 0.2,
            z: 0.3,
        };
        let a = Vector3 {
            x: 0.5,
            y: -0.25,
            z: 9.81,
        };
        let r = imu_to_trunk(w, a, ImuAxes::default(), None);
        assert_eq!(
            r,
            ImuReading {
                accel_x: 0.5,
                accel_y: -0.25,
                accel_z: Some(9.81),
                gyro_roll: 0.1,
                gyro_pitch: 0.2,
                gyro_yaw: Some(0.3),
            }
        );
        let r = imu_to_trunk(
            w,
            a,
            ImuAxes {
                accel_z: false,
                gyro_yaw: false,
            },
            None,
        );
        assert_eq!((r.accel_z, r.gyro_yaw), (None, None));
        assert_eq!((r.accel_x, r.gyro_roll), (0.5, 0.1));
    }

    #[test]
    fn a_turned_mount_is_turned_back_into_the_trunk_frame() {
        // The board turned 90° to the left about z: its x axis points to the trunk's
        // left (trunk y), its y axis backwards (trunk -x). Pitching forward at
        // 0.2 rad/s about trunk y, the board reads the rate on its x axis; a forward
        // specific force of 0.5 m/s² reads on its -y axis.
        let mount = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let w = Vector3 {
            x: 0.2,
            y: 0.0,
            z: 0.0,
        };
        let a = Vector3 {
            x: 0.0,
            y: -0.5,
            z: 9.8,
        };
        let r = imu_to_trunk(w, a, ImuAxes::default(), Some(&mount));
        assert!((r.gyro_pitch - 0.2).abs() < 1e-12 && r.gyro_roll.abs() < 1e-12);
        assert!((r.accel_x - 0.5).abs() < 1e-12 && r.accel_y.abs() < 1e-12);
        assert!(r.accel_z.is_some_and(|z| (z - 9.8).abs() < 1e-12));
    }
}
