//! A simulated body's collision shapes as robot-agnostic [`LinkShape`]s, for
//! drawing the robot ([`upright_core::Robot::scene_links`]).
//!
//! Each collider attached to a body becomes the shapes it is simulated as, in the
//! body's frame (m): cuboids as boxes, balls as spheres, capsules and cylinders
//! (rapier's axis y) turned onto the shape pose's z axis, convex polyhedra (the
//! hulls collision meshes are simulated as) as triangle meshes, compounds as their
//! parts, rounded cuboids and cylinders as their outer size. Other shapes (height
//! fields, triangle meshes, voxels) are not drawn.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::parry::shape::{Shape, TypedShape};
use rapier3d::prelude::*;
use upright_core::{LinkShape, ShapeKind};

use crate::jupp_robot::iso;
use crate::physics_world::PhysicsWorld3;

/// The shapes of every collider attached to `body`, in the body's frame, in the
/// order of the body's colliders.
pub(crate) fn body_shapes(world: &PhysicsWorld3, body: RigidBodyHandle) -> Vec<LinkShape> {
    let mut out = Vec::new();
    let Some(b) = world.bodies.get(body) else {
        return out;
    };
    for &h in b.colliders() {
        if let Some(c) = world.colliders.get(h) {
            let pose = c
                .position_wrt_parent()
                .map_or_else(Isometry3::identity, iso);
            push_shape(c.shape(), pose, &mut out);
        }
    }
    out
}

fn v(p: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z))
}

/// Rapier's cylinders stand along their y axis, the drawn ones along z: the turn
/// from the drawn frame into rapier's.
fn y_up() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2)
}

fn push_shape(shape: &dyn Shape, pose: Isometry3<f64>, out: &mut Vec<LinkShape>) {
    let kind = match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => ShapeKind::Box {
            size: (2.0 * v(c.half_extents)).into(),
        },
        TypedShape::RoundCuboid(c) => ShapeKind::Box {
            size: (2.0 * v(c.inner_shape.half_extents)
                + Vector3::repeat(2.0 * f64::from(c.border_radius)))
            .into(),
        },
        TypedShape::Ball(b) => ShapeKind::Sphere {
            radius: f64::from(b.radius),
        },
        TypedShape::Capsule(c) => {
            let (a, b) = (v(c.segment.a), v(c.segment.b));
            let axis = b - a;
            // Along −z (or a point): half a turn about x.
            let turn = UnitQuaternion::rotation_between(&Vector3::z(), &axis)
                .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI));
            let local = Isometry3::from_parts(Translation3::from((a + b) / 2.0), turn);
            out.push(LinkShape {
                pose: pose * local,
                kind: ShapeKind::Capsule {
                    radius: f64::from(c.radius),
                    length: axis.norm(),
                },
            });
            return;
        }
        TypedShape::Cylinder(c) => {
            out.push(cylinder(
                pose,
                f64::from(c.radius),
                f64::from(c.half_height),
            ));
            return;
        }
        TypedShape::RoundCylinder(c) => {
            let r = f64::from(c.border_radius);
            let inner = &c.inner_shape;
            out.push(cylinder(
                pose,
                f64::from(inner.radius) + r,
                f64::from(inner.half_height) + r,
            ));
            return;
        }
        TypedShape::ConvexPolyhedron(p) => {
            let (points, triangles) = p.to_trimesh();
            ShapeKind::Mesh {
                vertices: points
                    .iter()
                    .map(|q| [f64::from(q.x), f64::from(q.y), f64::from(q.z)])
                    .collect(),
                triangles,
            }
        }
        TypedShape::Compound(c) => {
            for (part_pose, part) in c.shapes() {
                push_shape(part.as_ref(), pose * iso(part_pose), out);
            }
            return;
        }
        _ => return,
    };
    out.push(LinkShape { pose, kind });
}

/// A rapier cylinder (axis y) at `pose` as a drawn one (axis z).
fn cylinder(pose: Isometry3<f64>, radius: f64, half_height: f64) -> LinkShape {
    LinkShape {
        pose: pose * Isometry3::from_parts(Translation3::identity(), y_up()),
        kind: ShapeKind::Cylinder {
            radius,
            length: 2.0 * half_height,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes(shape: SharedShape) -> Vec<LinkShape> {
        let mut out = Vec::new();
        push_shape(shape.as_ref(), Isometry3::identity(), &mut out);
        out
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
    }

    #[test]
    fn boxes_and_spheres_keep_their_sizes() {
        let s = shapes(SharedShape::cuboid(0.1, 0.2, 0.3));
        let ShapeKind::Box { size } = s[0].kind else {
            panic!("{s:?}")
        };
        assert!(close(&size, &[0.2, 0.4, 0.6]), "{size:?}");
        let s = shapes(SharedShape::ball(0.05));
        assert!(matches!(s[0].kind, ShapeKind::Sphere { radius } if (radius - 0.05).abs() < 1e-7));
    }

    /// Rapier's capsules and cylinders along y are drawn along the shape pose's z.
    #[test]
    fn capsules_and_cylinders_turn_onto_z() {
        for s in [
            shapes(SharedShape::capsule_y(0.035, 0.018)),
            shapes(SharedShape::cylinder(0.035, 0.018)),
        ] {
            assert_eq!(s.len(), 1);
            let (ShapeKind::Capsule { radius, length } | ShapeKind::Cylinder { radius, length }) =
                s[0].kind
            else {
                panic!("{s:?}")
            };
            assert!(close(&[radius, length], &[0.018, 0.07]), "{s:?}");
            let axis = s[0].pose.rotation * Vector3::z();
            assert!(close(axis.abs().as_slice(), &[0.0, 1.0, 0.0]), "{axis:?}");
        }
    }

    #[test]
    fn convex_hulls_are_closed_meshes() {
        let pts = [
            Vector::new(0.0, 0.0, 0.0),
            Vector::new(1.0, 0.0, 0.0),
            Vector::new(0.0, 1.0, 0.0),
            Vector::new(0.0, 0.0, 1.0),
        ];
        let hull = SharedShape::convex_hull(&pts).expect("hull");
        let s = shapes(hull);
        let ShapeKind::Mesh {
            vertices,
            triangles,
        } = &s[0].kind
        else {
            panic!("{s:?}")
        };
        assert_eq!((vertices.len(), triangles.len()), (4, 4));
    }
}
