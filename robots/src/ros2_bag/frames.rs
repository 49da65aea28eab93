//! The one place where ROS conventions become upright's: IMU axes and units.

use upright_core::ImuReading;

use super::config::ImuAxes;
use super::msgs::Vector3;

/// Converts a `sensor_msgs/msg/Imu`'s angular velocity and linear acceleration to
/// upright's [`ImuReading`].
///
/// **This is the identity on the values**, because the conventions agree:
///
/// - Frames: ROS REP 103 body frames are x forward, y left, z up, and REP 145 reports
///   IMU data in the sensor's frame; upright's trunk frame is the same (x forward,
///   y left, z up). The IMU is assumed mounted aligned with the trunk (a rotated mount
///   would need a mount rotation here; none is configurable yet).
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
) -> ImuReading {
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
        let r = imu_to_trunk(w, a, ImuAxes::default());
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
        );
        assert_eq!((r.accel_z, r.gyro_yaw), (None, None));
        assert_eq!((r.accel_x, r.gyro_roll), (0.5, 0.1));
    }
}
