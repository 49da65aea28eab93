//! A URDF as teams have them (exported from CAD or xacro), made ready for the
//! simulator: a massless dummy root above the trunk dropped, and every link's mass and
//! inertia checked for being a physical body of the link's size, so that a file in the
//! wrong units or with a sign slip is refused with the link's name instead of being
//! simulated.

use nalgebra::{Matrix3, Vector3};
use rapier3d_urdf::urdf_rs::{self, Geometry, JointType, Robot};

use crate::error::RobotBuildError;

/// How far the largest principal moment of inertia may exceed `m·r²`, `r` being the
/// farthest reach of the link's collision shapes from its centre of mass: a mass
/// within `r` of its centre has at most `m·r²` about any axis, and the factor leaves
/// room for mass outside the collision shapes (cables, a shell). An inertia in
/// kg·cm² or g·mm² written as kg·m² is 10⁴–10⁹ times too large.
pub const MAX_INERTIA_RATIO: f64 = 4.0;
/// How far below `m·r²` the largest principal moment may be, as a share: a slender
/// rod about its cross axis has `m·r²/3`, a link whose mass sits in a small servo
/// inside a large shape less, but not a thousandth (an inertia written in tonne·m² or
/// for the wrong mass).
pub const MIN_INERTIA_RATIO: f64 = 1e-3;

/// Drops a dummy root above the trunk link, then checks every link's inertia.
///
/// A dummy root is what CAD exports put above the robot (`base_link`, `world`): a link
/// without mass or collision shapes whose only joint is a fixed one to the trunk. The
/// trunk is the root of the simulated robot, so such links are removed (repeatedly);
/// any other link above the trunk is left for the kinematic tree to refuse.
///
/// # Errors
/// [`RobotBuildError::Urdf`] naming the link whose inertia is not a physical body's
/// (see [`check_inertia`]).
pub fn prepare(mut robot: Robot, trunk_link: &str, file: &str) -> Result<Robot, RobotBuildError> {
    while let Some(j) = robot.joints.iter().position(|j| j.child.link == trunk_link) {
        let parent = robot.joints[j].parent.link.clone();
        let dummy = matches!(robot.joints[j].joint_type, JointType::Fixed)
            && robot
                .links
                .iter()
                .find(|l| l.name == parent)
                .is_some_and(|l| l.inertial.mass.value == 0.0 && l.collision.is_empty())
            && robot
                .joints
                .iter()
                .filter(|k| k.parent.link == parent || k.child.link == parent)
                .count()
                == 1;
        if !dummy {
            break;
        }
        robot.joints.remove(j);
        robot.links.retain(|l| l.name != parent);
    }
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new("."));
    for link in &mut robot.links {
        let err = |message: String| RobotBuildError::Urdf {
            file: file.to_string(),
            message,
        };
        check_inertia(link).map_err(err)?;
        for c in &mut link.collision {
            if let Geometry::Mesh { filename, .. } = &mut c.geometry {
                let found = resolve_mesh(filename, dir).map_err(|m| {
                    err(format!(
                        "link `{}`: collision mesh `{filename}`: {m}",
                        link.name
                    ))
                })?;
                *filename = found.display().to_string();
            }
        }
    }
    Ok(robot)
}

/// The file a URDF mesh reference names, looked up relative to the URDF's directory
/// `dir`: a relative path as it is; `package://NAME/PATH` as ROS lays packages out
/// (the URDF in `NAME/urdf/`, so `PATH` is taken below `dir`'s parent, then below
/// `dir`); `file://PATH` as the path. Only STL files are read (as convex hulls).
///
/// # Errors
/// Where it was looked for, or the format that is not read.
pub fn resolve_mesh(reference: &str, dir: &std::path::Path) -> Result<std::path::PathBuf, String> {
    let candidates: Vec<std::path::PathBuf> =
        if let Some(rest) = reference.strip_prefix("package://") {
            let path = rest.split_once('/').map_or("", |(_, p)| p);
            let up = dir.parent().unwrap_or(dir);
            vec![up.join(path), dir.join(path)]
        } else if let Some(path) = reference.strip_prefix("file://") {
            vec![std::path::PathBuf::from(path)]
        } else {
            vec![dir.join(reference)]
        };
    let found = candidates.iter().find(|p| p.is_file()).ok_or_else(|| {
        let places: Vec<String> = candidates.iter().map(|p| p.display().to_string()).collect();
        format!(
            "not found (looked for {}); mesh paths are taken relative to the URDF's directory",
            places.join(" and ")
        )
    })?;
    let stl = found
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if !stl {
        return Err(format!(
            "{}: only STL collision meshes are read (loaded as their convex hulls); convert \
             it, or use primitive shapes",
            found.display()
        ));
    }
    Ok(found.clone())
}

/// How far the description's sole may lie from the foot's first collision box, m
/// (the URDF's figures are rounded to a tenth of a millimetre or so).
pub const SOLE_TOLERANCE_M: f64 = 5e-4;

/// Checks that each foot link's first collision shape is an unrotated box whose bottom
/// face is the description's sole (`sole_offset` its centre, the right foot's mirrored
/// in y, and `sole_size` its length and width): the support polygon the indicators
/// measure against is the description's, the contact the physics makes is the box's.
///
/// # Errors
/// [`RobotBuildError::Urdf`] for a foot without a box first, and the description's
/// field error for a sole that is not the box's bottom face.
pub fn check_soles(
    robot: &Robot,
    desc: &crate::JuppDescription,
    file: &str,
) -> Result<(), RobotBuildError> {
    let urdf_err = |message: String| RobotBuildError::Urdf {
        file: file.to_string(),
        message,
    };
    for (side, name) in [&desc.feet.0, &desc.feet.1].into_iter().enumerate() {
        let Some(link) = robot.links.iter().find(|l| &l.name == name) else {
            continue; // the kinematic tree names a missing foot link
        };
        let first = link.collision.first();
        let Some((o, size)) = first.and_then(|c| match &c.geometry {
            Geometry::Box { size } => Some((&c.origin, size.0)),
            _ => None,
        }) else {
            return Err(urdf_err(format!(
                "foot link `{name}`: its first collision shape must be a box, the sole \
                 (it is {})",
                first.map_or("missing".to_string(), |c| format!("{:?}", c.geometry)
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .to_lowercase())
            )));
        };
        if o.rpy.0.iter().any(|a| *a != 0.0) {
            return Err(urdf_err(format!(
                "foot link `{name}`: its sole box must not be rotated in the foot's frame \
                 (rpy {:?})",
                o.rpy.0
            )));
        }
        let (x, y, z) = desc.sole_offset;
        let (wx, wy, wz) = desc.sole_offsets()[side];
        let want = [wx, wy, wz];
        let got = [o.xyz.0[0], o.xyz.0[1], o.xyz.0[2] - 0.5 * size[2]];
        let off = (0..3).map(|k| (want[k] - got[k]).abs()).fold(0.0, f64::max);
        let size_off = (desc.sole_size.0 - size[0])
            .abs()
            .max((desc.sole_size.1 - size[1]).abs());
        if off > SOLE_TOLERANCE_M {
            return Err(RobotBuildError::field(
                desc.source_name(),
                "sole_offset",
                format!(
                    "({x}, {y}, {z}){} is not the bottom face centre of foot link `{name}`'s \
                     sole box in {file}, ({:.4}, {:.4}, {:.4})",
                    if side == 1 {
                        ", mirrored for the right foot,"
                    } else {
                        ""
                    },
                    got[0],
                    got[1],
                    got[2]
                ),
            ));
        }
        if size_off > SOLE_TOLERANCE_M {
            return Err(RobotBuildError::field(
                desc.source_name(),
                "sole_size",
                format!(
                    "({}, {}) is not the size of foot link `{name}`'s sole box in {file}, \
                     ({}, {})",
                    desc.sole_size.0, desc.sole_size.1, size[0], size[1]
                ),
            ));
        }
    }
    Ok(())
}

/// Checks that a link's mass and inertia can be a body of its size: for a link with
/// mass, the inertia matrix's principal moments positive and each at most the sum of
/// the other two (as every rigid body's are), and the largest within
/// [`MIN_INERTIA_RATIO`]`·m·r²` and [`MAX_INERTIA_RATIO`]`·m·r²` of the reach `r` of its
/// collision shapes from its centre of mass (when it has shapes of known size; meshes
/// are not measured). A massless link is a frame and is not checked.
///
/// # Errors
/// The reason, naming the link and the numbers.
pub fn check_inertia(link: &urdf_rs::Link) -> Result<(), String> {
    let m = link.inertial.mass.value;
    if m <= 0.0 {
        return Ok(());
    }
    let i = &link.inertial.inertia;
    let mat = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let mut p: Vec<f64> = mat.symmetric_eigenvalues().iter().copied().collect();
    p.sort_by(f64::total_cmp);
    let moments = format!("{:.3e}, {:.3e}, {:.3e} kg·m²", p[0], p[1], p[2]);
    let name = &link.name;
    // A tolerance of rounding in the file's digits.
    let tol = 1e-6 * p[2].abs();
    if p[0] <= 0.0 && !(p[0].abs() <= tol && p[2] > 0.0) {
        return Err(format!(
            "link `{name}`: its inertia is not a body's: principal moments {moments}; each \
             must be positive (ixx, iyy, izz > 0, and ixy, ixz, iyz small enough)"
        ));
    }
    if p[0] + p[1] < p[2] - tol {
        return Err(format!(
            "link `{name}`: its inertia is not a body's: principal moments {moments}; the \
             largest must not exceed the sum of the other two"
        ));
    }
    let o = link.inertial.origin.xyz.0;
    let com = Vector3::new(o[0], o[1], o[2]);
    // The farthest reach of the collision shapes from the centre of mass, m; `None`
    // for a link with a mesh, whose size is not read here.
    let reach = link.collision.iter().try_fold(0.0_f64, |far, c| {
        let radius = match &c.geometry {
            Geometry::Box { size } => 0.5 * Vector3::new(size.0[0], size.0[1], size.0[2]).norm(),
            Geometry::Cylinder { radius, length } => {
                (radius * radius + 0.25 * length * length).sqrt()
            }
            Geometry::Capsule { radius, length } => radius + 0.5 * length,
            Geometry::Sphere { radius } => *radius,
            Geometry::Mesh { .. } => return None,
        };
        let x = c.origin.xyz.0;
        Some(far.max((Vector3::new(x[0], x[1], x[2]) - com).norm() + radius))
    });
    if let Some(reach) = reach.filter(|r| *r > 0.0) {
        let ratio = p[2] / (m * reach * reach);
        let bound = m * reach * reach;
        if ratio > MAX_INERTIA_RATIO {
            return Err(format!(
                "link `{name}`: its inertia is too large for its mass and size: largest \
                 principal moment {:.3e} kg·m², {ratio:.3e} times m·r² = {bound:.3e} kg·m² \
                 of its {m} kg within r = {reach:.4} m of its centre of mass (at most \
                 {MAX_INERTIA_RATIO}); is it in kg·m²?",
                p[2]
            ));
        }
        if ratio < MIN_INERTIA_RATIO {
            return Err(format!(
                "link `{name}`: its inertia is too small for its mass and size: largest \
                 principal moment {:.3e} kg·m², {ratio:.3e} times m·r² = {bound:.3e} kg·m² \
                 of its {m} kg within r = {reach:.4} m of its centre of mass (at least \
                 {MIN_INERTIA_RATIO}); is it in kg·m², and the mass in kg?",
                p[2]
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jupp_description::{JUPP_URDF, OP3_URDF, parse_urdf};

    /// The shipped URDF with the first `<inertia .../>` of link `link` replaced.
    fn with_inertia(urdf: &str, link: &str, inertia: &str) -> String {
        let at = urdf.find(&format!("<link name=\"{link}\"")).expect("link");
        let i = at + urdf[at..].find("<inertia ").expect("inertia");
        let end = i + urdf[i..].find("/>").expect("end") + 2;
        format!("{}<inertia {inertia}/>{}", &urdf[..i], &urdf[end..])
    }

    fn prepared(urdf: &str) -> Result<Robot, RobotBuildError> {
        prepare(
            parse_urdf(urdf, "x.urdf").expect("parses"),
            "trunk",
            "x.urdf",
        )
    }

    #[test]
    fn the_shipped_robots_have_physical_inertias() {
        prepared(JUPP_URDF).expect("jupp");
        prepare(
            parse_urdf(OP3_URDF, "op3.urdf").expect("op3"),
            "body_link",
            "op3.urdf",
        )
        .expect("op3");
    }

    #[test]
    fn an_inertia_in_the_wrong_units_or_not_a_body_is_refused_with_the_link_name() {
        let cases = [
            // kg·cm² written as kg·m²: 10⁴ times too large.
            (
                r#"ixx="12" ixy="0" ixz="0" iyy="12" iyz="0" izz="5""#,
                "link `l_shank`: its inertia is too large for its mass and size",
            ),
            (
                r#"ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9""#,
                "link `l_shank`: its inertia is too small",
            ),
            (
                r#"ixx="-1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4""#,
                "link `l_shank`: its inertia is not a body's: principal moments -1.000e-4",
            ),
            (
                r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#,
                "link `l_shank`: its inertia is not a body's",
            ),
            (
                r#"ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-4""#,
                "the largest must not exceed the sum of the other two",
            ),
        ];
        for (inertia, want) in cases {
            let e = prepared(&with_inertia(JUPP_URDF, "l_shank", inertia))
                .expect_err(inertia)
                .to_string();
            assert!(
                e.starts_with("x.urdf: ") && e.contains(want),
                "{inertia}: {e}"
            );
        }
    }

    #[test]
    fn the_sole_must_be_the_foot_boxs_bottom_face() {
        use crate::jupp_description::{JUPP_RON, OP3_RON};
        let desc = crate::JuppDescription::parse(JUPP_RON, "j.ron").expect("ron");
        let urdf = parse_urdf(JUPP_URDF, "x.urdf").expect("urdf");
        check_soles(&urdf, &desc, "x.urdf").expect("jupp");
        let op3 = crate::JuppDescription::parse(OP3_RON, "o.ron").expect("ron");
        check_soles(
            &parse_urdf(OP3_URDF, "o.urdf").expect("urdf"),
            &op3,
            "o.urdf",
        )
        .expect("op3");
        let shifted = crate::JuppDescription {
            sole_offset: (0.005, 0.0, -0.035),
            ..desc.clone()
        };
        let e = check_soles(&urdf, &shifted, "x.urdf")
            .expect_err("5 mm low")
            .to_string();
        assert!(
            e.starts_with("j.ron: field `sole_offset`: (0.005, 0, -0.035) is not the bottom face centre of foot link `l_foot`'s sole box in x.urdf, (0.0050, 0.0000, -0.0300)"),
            "{e}"
        );
        let wide = crate::JuppDescription {
            sole_size: (0.10, 0.08),
            ..desc.clone()
        };
        let e = check_soles(&urdf, &wide, "x.urdf")
            .expect_err("wider")
            .to_string();
        assert!(e.contains("field `sole_size`"), "{e}");
        let sphere = JUPP_URDF.replacen(
            "<geometry><box size=\"0.1 0.06 0.012\"/></geometry>",
            "<geometry><sphere radius=\"0.03\"/></geometry>",
            1,
        );
        let e = check_soles(
            &parse_urdf(&sphere, "x.urdf").expect("urdf"),
            &desc,
            "x.urdf",
        )
        .expect_err("sphere")
        .to_string();
        assert!(
            e.contains("foot link `l_foot`: its first collision shape must be a box, the sole (it is sphere"),
            "{e}"
        );
    }

    #[test]
    fn a_dummy_root_above_the_trunk_is_dropped_and_a_heavy_one_is_not() {
        let dummy = JUPP_URDF.replacen(
            "<link name=\"trunk\">",
            "<link name=\"base_link\"/>\n  <joint name=\"base_fixed\" type=\"fixed\">\
             <parent link=\"base_link\"/><child link=\"trunk\"/>\
             <origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/></joint>\n  <link name=\"trunk\">",
            1,
        );
        let r = prepared(&dummy).expect("dummy root");
        let plain = prepared(JUPP_URDF).expect("jupp");
        assert_eq!(r.links.len(), plain.links.len());
        assert_eq!(r.joints.len(), plain.joints.len());
        assert!(r.links.iter().all(|l| l.name != "base_link"));
        // The robot built from it walks exactly as Jupp does.
        use upright_core::{MotionCommand, Robot as _};
        let walk = |urdf: &str| {
            let desc = crate::JuppDescription::parse(crate::jupp_description::JUPP_RON, "j.ron")
                .expect("ron");
            let mut r = crate::JuppRobot::new(desc, urdf, "x.urdf", crate::JuppOptions::default())
                .expect("builds");
            for _ in 0..50 {
                r.step(&MotionCommand::walk([0.5, 0.0, 0.0])).expect("step");
            }
            r.trunk_pose().translation.vector
        };
        assert_eq!(walk(&dummy), walk(JUPP_URDF));
        // With a mass it is a body, not a dummy: left in place (the kinematic tree
        // refuses it as a link above the trunk).
        let heavy = dummy.replacen(
            "<link name=\"base_link\"/>",
            "<link name=\"base_link\"><inertial><mass value=\"0.5\"/>\
             <inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/>\
             </inertial></link>",
            1,
        );
        let r = prepared(&heavy).expect("heavy root parses");
        assert!(r.links.iter().any(|l| l.name == "base_link"));
    }
}

#[cfg(test)]
mod mesh_tests {
    use crate::jupp_description::{JUPP_RON, JUPP_URDF};

    /// An ASCII STL of a box of half sizes `h` centred at the origin.
    fn box_stl(h: [f64; 3]) -> String {
        let v = |i: usize| {
            [
                if i & 1 == 0 { -h[0] } else { h[0] },
                if i & 2 == 0 { -h[1] } else { h[1] },
                if i & 4 == 0 { -h[2] } else { h[2] },
            ]
        };
        // Two triangles per face, by corner indices.
        let faces = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let mut s = String::from("solid box\n");
        for f in faces {
            for t in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
                s.push_str("facet normal 0 0 0\nouter loop\n");
                for i in t {
                    let p = v(i);
                    s.push_str(&format!("vertex {} {} {}\n", p[0], p[1], p[2]));
                }
                s.push_str("endloop\nendfacet\n");
            }
        }
        s.push_str("endsolid box\n");
        s
    }

    /// Jupp with its left shank's box replaced by the mesh reference `mesh`.
    fn with_shank_mesh(mesh: &str) -> String {
        JUPP_URDF.replacen(
            "<geometry><box size=\"0.04 0.04 0.12\"/></geometry>",
            &format!("<geometry><mesh filename=\"{mesh}\"/></geometry>"),
            1,
        )
    }

    fn build(
        urdf: &str,
        file: &std::path::Path,
    ) -> Result<crate::JuppRobot, crate::RobotBuildError> {
        let desc = crate::JuppDescription::parse(JUPP_RON, "j.ron").expect("ron");
        crate::JuppRobot::new(
            desc,
            urdf,
            &file.display().to_string(),
            crate::JuppOptions::default(),
        )
    }

    #[test]
    fn an_stl_collision_mesh_is_simulated_as_its_convex_hull() {
        let dir = tempfile::tempdir().expect("tempdir");
        let pkg = dir.path().join("jupp_description");
        std::fs::create_dir_all(pkg.join("urdf")).expect("dirs");
        std::fs::create_dir_all(pkg.join("meshes")).expect("dirs");
        std::fs::write(pkg.join("meshes/shank.STL"), box_stl([0.02, 0.02, 0.06])).expect("stl");
        let file = pkg.join("urdf/jupp.urdf");
        // A ROS package reference, and the same file by a relative path.
        for mesh in [
            "package://jupp_description/meshes/shank.STL",
            "../meshes/shank.STL",
        ] {
            let r = build(&with_shank_mesh(mesh), &file).expect(mesh);
            let plain = build(JUPP_URDF, &file).expect("jupp");
            // The hull of the box is the box: the same shank, the same robot.
            let shank = |r: &crate::JuppRobot| {
                let w = r.world();
                let mut out = Vec::new();
                for (_, c) in w.colliders.iter() {
                    let a = c.compute_aabb();
                    out.push([a.mins.z, a.maxs.z, a.maxs.x - a.mins.x]);
                }
                out
            };
            let (a, b) = (shank(&r), shank(&plain));
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                for k in 0..3 {
                    assert!((x[k] - y[k]).abs() < 1e-5, "{mesh}: {x:?} vs {y:?}");
                }
            }
        }
        let e = build(&with_shank_mesh("meshes/missing.stl"), &file)
            .expect_err("missing")
            .to_string();
        assert!(
            e.contains(
                "link `l_shank`: collision mesh `meshes/missing.stl`: not found (looked for "
            ) && e.contains("relative to the URDF's directory"),
            "{e}"
        );
        std::fs::write(pkg.join("meshes/shank.dae"), "<COLLADA/>").expect("dae");
        let e = build(&with_shank_mesh("../meshes/shank.dae"), &file)
            .expect_err("collada")
            .to_string();
        assert!(e.contains("only STL collision meshes are read"), "{e}");
        // A file that is not an STL: the loader makes no collider of it.
        std::fs::write(pkg.join("meshes/broken.stl"), "not an stl").expect("broken");
        let e = build(&with_shank_mesh("../meshes/broken.stl"), &file)
            .expect_err("broken")
            .to_string();
        assert!(
            e.contains("link `l_shank`: 1 collision shapes in the file, 0 loaded"),
            "{e}"
        );
    }
}
