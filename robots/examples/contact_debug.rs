//! Prints the contact manifolds of the soles (debugging the foot force sensors).
use rapier3d::prelude::*;
use upright_core::{MotionCommand, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn main() {
    let mut r = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    let cmd = MotionCommand {
        stop: true,
        ..MotionCommand::default()
    };
    for _ in 0..200 {
        r.step(&cmd).expect("step");
    }
    let w = r.world();
    for pair in w.narrow_phase.contact_pairs() {
        let rig = pair.rigid();
        if let Some(rig) = rig {
            println!(
                "pair {:?} {:?}: manifolds {} clusters {}",
                pair.collider1,
                pair.collider2,
                rig.manifolds.len(),
                rig.solver_clusters.len()
            );
            for m in pair.solver_manifolds() {
                let s: f32 = m.points.iter().map(|p| p.data.impulse).sum();
                println!(
                    "  solver manifold {} points, impulse sum {} (N: {}), solver contacts {}",
                    m.points.len(),
                    s,
                    s / 0.001,
                    m.data.solver_contacts.len()
                );
                for p in &m.points {
                    println!(
                        "    p {:?} imp {} dist {}",
                        p.local_p1, p.data.impulse, p.dist
                    );
                }
            }
            for m in &rig.manifolds {
                let s: f32 = m.points.iter().map(|p| p.data.impulse).sum();
                println!("  manifold {} points, impulse sum {}", m.points.len(), s);
            }
        }
    }
    println!("feet {:?}", r.readings().feet);
}
