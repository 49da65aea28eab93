//! Checking a channel's `ros2msg` schema text against the field layout the bag robot
//! decodes.
//!
//! CDR is positional: a payload decodes as whatever struct it is read into, so a bag
//! whose `Imu` was defined differently (a custom fork, another field order) would
//! decode into wrong numbers without an error. The schema text that rosbag2 stores
//! with each channel is the type's `.msg` file followed by each dependency's, after a
//! line of `=` and a line `MSG: pkg/msg/Name` (or `pkg/Name`). [`check_definition`]
//! parses it and compares the fields (type and name, in order) of the root type and
//! of every nested type it defines with [`expected_layout`].
//!
//! Parsing: `#` starts a comment; blank lines are skipped; a line whose name is
//! followed by `=` is a constant (not on the wire) and skipped; a third token is a
//! default value and ignored. Type names compare by their last path component
//! (`std_msgs/Header`, `std_msgs/msg/Header` and `Header` are the same); bounded
//! sequences and strings (`float64[<=9]`, `string<=8`) are encoded as the unbounded
//! ones and compare equal to them.
//!
//! An empty schema text (some recorders store none) is accepted without a check; the
//! caller reports it. A nested type whose definition the text leaves out is not
//! checked.

use std::collections::BTreeMap;

/// A field: its type (normalised, see the module doc) and name.
pub type Field = (String, String);

/// The fields of every type the bag robot decodes, by normalised type name, in
/// `.msg` order (ROS 2 Jazzy's definitions).
pub fn expected_layout(type_name: &str) -> Option<&'static [(&'static str, &'static str)]> {
    Some(match type_name {
        "Time" => &[("int32", "sec"), ("uint32", "nanosec")],
        "Header" => &[("Time", "stamp"), ("string", "frame_id")],
        "Vector3" => &[("float64", "x"), ("float64", "y"), ("float64", "z")],
        "Quaternion" => &[
            ("float64", "x"),
            ("float64", "y"),
            ("float64", "z"),
            ("float64", "w"),
        ],
        "Imu" => &[
            ("Header", "header"),
            ("Quaternion", "orientation"),
            ("float64[9]", "orientation_covariance"),
            ("Vector3", "angular_velocity"),
            ("float64[9]", "angular_velocity_covariance"),
            ("Vector3", "linear_acceleration"),
            ("float64[9]", "linear_acceleration_covariance"),
        ],
        "JointState" => &[
            ("Header", "header"),
            ("string[]", "name"),
            ("float64[]", "position"),
            ("float64[]", "velocity"),
            ("float64[]", "effort"),
        ],
        "MultiArrayDimension" => &[
            ("string", "label"),
            ("uint32", "size"),
            ("uint32", "stride"),
        ],
        "MultiArrayLayout" => &[("MultiArrayDimension[]", "dim"), ("uint32", "data_offset")],
        "Float64MultiArray" => &[("MultiArrayLayout", "layout"), ("float64[]", "data")],
        _ => return None,
    })
}

/// The last path component of a type name, with bounds removed: `std_msgs/msg/Header`
/// → `Header`, `float64[<=9]` → `float64[]`, `string<=8` → `string`.
pub fn normalise_type(t: &str) -> String {
    let (base, array) = match t.find('[') {
        Some(i) => (&t[..i], &t[i..]),
        None => (t, ""),
    };
    let base = base.rsplit('/').next().unwrap_or(base);
    let base = base.split("<=").next().unwrap_or(base);
    let array = if array.starts_with("[<=") {
        "[]"
    } else {
        array
    };
    format!("{base}{array}")
}

/// The element type of an array type (`Vector3[]` → `Vector3`), or the type.
fn element_type(t: &str) -> &str {
    t.split('[').next().unwrap_or(t)
}

/// Parses the fields of one `.msg` section.
fn parse_fields(text: &str) -> Vec<Field> {
    let mut fields = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        let mut tokens = line.split_whitespace();
        let (Some(ty), Some(name)) = (tokens.next(), tokens.next()) else {
            continue;
        };
        // A constant: `uint8 NAME=1` or `uint8 NAME = 1`.
        if name.contains('=') || tokens.next().is_some_and(|t| t.starts_with('=')) {
            continue;
        }
        fields.push((normalise_type(ty), name.to_string()));
    }
    fields
}

/// The sections of a `ros2msg` schema text: the root's fields under `root`, then
/// each `MSG:` section's under its normalised type name.
pub fn parse_definition(root: &str, text: &str) -> BTreeMap<String, Vec<Field>> {
    let mut sections = BTreeMap::new();
    let mut name = normalise_type(root);
    let mut body = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let is_separator = line.len() >= 3 && line.trim().chars().all(|c| c == '=');
        if is_separator
            && lines
                .peek()
                .is_some_and(|l| l.trim_start().starts_with("MSG:"))
        {
            sections.insert(std::mem::take(&mut name), parse_fields(&body));
            body.clear();
            let header = lines.next().unwrap_or("");
            name = normalise_type(header.trim_start().trim_start_matches("MSG:").trim());
            continue;
        }
        body.push_str(line);
        body.push('\n');
    }
    sections.insert(name, parse_fields(&body));
    sections
}

/// Compares the schema text `text` of a channel of type `root` with the layout the
/// robot decodes: `Ok(true)` if checked and equal, `Ok(false)` if the text is empty
/// (nothing to check).
///
/// # Errors
/// A message naming the type and the first differing field, e.g.
/// `Imu field 3: expected float64[9] angular_velocity_covariance, found Vector3 angular_velocity`.
pub fn check_definition(root: &str, text: &str) -> Result<bool, String> {
    if text.trim().is_empty() {
        return Ok(false);
    }
    let sections = parse_definition(root, text);
    let mut todo = vec![normalise_type(root)];
    let mut done = Vec::new();
    while let Some(ty) = todo.pop() {
        if done.contains(&ty) {
            continue;
        }
        let (Some(expected), Some(found)) = (expected_layout(&ty), sections.get(&ty)) else {
            done.push(ty);
            continue;
        };
        for (i, want) in expected.iter().enumerate() {
            let got = found.get(i);
            if got.is_none_or(|(t, n)| t != want.0 || n != want.1) {
                return Err(format!(
                    "{ty} field {i}: expected `{} {}`, found {}",
                    want.0,
                    want.1,
                    got.map_or("no field".to_string(), |(t, n)| format!("`{t} {n}`"))
                ));
            }
            let inner = element_type(want.0);
            if expected_layout(inner).is_some() {
                todo.push(inner.to_string());
            }
        }
        if found.len() > expected.len() {
            let (t, n) = &found[expected.len()];
            return Err(format!(
                "{ty} has {} fields, {} expected; the first extra is `{t} {n}`",
                found.len(),
                expected.len()
            ));
        }
        done.push(ty);
    }
    Ok(true)
}

/// The canonical `ros2msg` schema text of `root` (one of [`expected_layout`]'s types,
/// by ROS 2 name, e.g. `sensor_msgs/msg/Imu`) with its dependencies, as rosbag2 writes
/// it; for tests and fixtures.
pub fn canonical_definition(root: &str) -> String {
    fn section(ty: &str) -> String {
        expected_layout(ty)
            .unwrap_or(&[])
            .iter()
            .map(|(t, n)| format!("{t} {n}\n"))
            .collect()
    }
    fn full(ty: &str) -> &'static str {
        match ty {
            "Time" => "builtin_interfaces/msg/Time",
            "Header" => "std_msgs/msg/Header",
            "Vector3" => "geometry_msgs/msg/Vector3",
            "Quaternion" => "geometry_msgs/msg/Quaternion",
            "MultiArrayDimension" => "std_msgs/msg/MultiArrayDimension",
            "MultiArrayLayout" => "std_msgs/msg/MultiArrayLayout",
            _ => "",
        }
    }
    let root_ty = normalise_type(root);
    let mut text = section(&root_ty);
    let mut todo = vec![root_ty.clone()];
    let mut seen = vec![root_ty];
    while let Some(ty) = todo.pop() {
        for (t, _) in expected_layout(&ty).unwrap_or(&[]) {
            let inner = element_type(t).to_string();
            if expected_layout(&inner).is_some() && !seen.contains(&inner) {
                text.push_str(&"=".repeat(80));
                text.push_str(&format!("\nMSG: {}\n", full(&inner)));
                text.push_str(&section(&inner));
                seen.push(inner.clone());
                todo.push(inner);
            }
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Imu definition as rosbag2 (Jazzy) stores it, comments and all.
    const ROSBAG2_IMU: &str = "\
# This is a message to hold data from an IMU (Inertial Measurement Unit)
#
# If the covariance of the measurement is known, it should be filled in (if all you know is the
# variance of each measurement, e.g. from the datasheet, just put those along the diagonal)

std_msgs/Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z

================================================================================
MSG: geometry_msgs/Quaternion
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1

================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z

================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id

================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
";

    #[test]
    fn rosbag2s_imu_definition_passes() {
        assert_eq!(
            check_definition("sensor_msgs/msg/Imu", ROSBAG2_IMU),
            Ok(true)
        );
    }

    #[test]
    fn the_canonical_definitions_pass() {
        for root in [
            "sensor_msgs/msg/Imu",
            "sensor_msgs/msg/JointState",
            "std_msgs/msg/Float64MultiArray",
        ] {
            let text = canonical_definition(root);
            assert_eq!(check_definition(root, &text), Ok(true), "{root}:\n{text}");
        }
        assert!(
            canonical_definition("std_msgs/msg/Float64MultiArray")
                .contains("MSG: std_msgs/msg/MultiArrayDimension")
        );
    }

    #[test]
    fn a_reordered_or_retyped_field_is_named() {
        let swapped = ROSBAG2_IMU.replace(
            "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance",
            "float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 angular_velocity",
        );
        let e = check_definition("sensor_msgs/msg/Imu", &swapped).expect_err("swapped");
        assert_eq!(
            e,
            "Imu field 3: expected `Vector3 angular_velocity`, found `float64[9] angular_velocity_covariance`"
        );
        // A nested type: float32 vectors.
        let f32 = ROSBAG2_IMU.replace(
            "float64 x\nfloat64 y\nfloat64 z",
            "float32 x\nfloat32 y\nfloat32 z",
        );
        let e = check_definition("sensor_msgs/msg/Imu", &f32).expect_err("float32");
        assert!(
            e.starts_with("Vector3 field 0: expected `float64 x`"),
            "{e}"
        );
        // An extra field at the end.
        let extra = canonical_definition("sensor_msgs/msg/JointState").replacen(
            "float64[] effort\n",
            "float64[] effort\nfloat64 temperature\n",
            1,
        );
        let e = check_definition("sensor_msgs/msg/JointState", &extra).expect_err("extra");
        assert!(e.contains("first extra is `float64 temperature`"), "{e}");
    }

    #[test]
    fn constants_defaults_bounds_and_empty_text() {
        let text = "uint8 MODE_A=0\nuint8 MODE_B = 1\nstring<=8 label \"x\"\nuint32 size\nuint32 stride 4\n";
        assert_eq!(
            parse_fields(text),
            [
                ("string".to_string(), "label".to_string()),
                ("uint32".into(), "size".into()),
                ("uint32".into(), "stride".into())
            ]
        );
        assert_eq!(normalise_type("float64[<=9]"), "float64[]");
        assert_eq!(normalise_type("std_msgs/msg/Header"), "Header");
        assert_eq!(check_definition("sensor_msgs/msg/Imu", "  \n"), Ok(false));
    }
}
