//! The scene recorder: what a run's 3D picture needs per control tick beside the
//! signals — every link's world pose and the true support polygon — and the pushes
//! with the force each applied. Recorded only when asked
//! ([`crate::Run::record_scene`]); a run that does not record does no work for it.
//!
//! Ground truth, for visualisation only (`run.mcap`). Ticks are recorded at the same
//! point of [`crate::Run::step`] as the [`crate::TimeSeries`] rows, so tick `i` of a
//! scene started together with the signals is row `i` of the signals.

use nalgebra::Isometry3;

use crate::disturbance::Push;
use crate::robot::Robot;
use crate::scene::{AppliedPush, SceneLink};

/// A push as the scene recorded it.
#[derive(Clone, Debug, PartialEq)]
pub struct PushMark {
    /// Time the push started, s (the tick it fired at).
    pub t: f64,
    /// The push as scheduled (point name, impulse N·s, duration s).
    pub push: Push,
    /// Where and with what force the robot applies it (`None`: the robot does not
    /// say, [`crate::Robot::active_push`]).
    pub applied: Option<AppliedPush>,
}

/// Link poses and support polygons per tick, and the pushes, of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneSeries {
    /// The robot's links and their shapes ([`crate::Robot::scene_links`]), static;
    /// empty for a robot without a body to draw.
    pub links: Vec<SceneLink>,
    /// Time of each recorded tick, s.
    pub times: Vec<f64>,
    /// World pose of every link at every tick, tick-major: `links.len()` per tick,
    /// in the order of `links`.
    poses: Vec<Isometry3<f64>>,
    /// Start of each tick's polygon in `polygon_points`, and one past the last.
    polygon_starts: Vec<usize>,
    /// The true support polygons' vertices (world frame, ground plane, m,
    /// counter-clockwise), all ticks after each other.
    polygon_points: Vec<[f64; 2]>,
    /// The pushes, in firing order.
    pub pushes: Vec<PushMark>,
    /// Scratch for one tick's poses.
    scratch: Vec<Isometry3<f64>>,
}

impl SceneSeries {
    /// An empty recording of a robot with `links` (expected ticks: `capacity`).
    pub fn new(links: Vec<SceneLink>, capacity: usize) -> Self {
        Self {
            poses: Vec::with_capacity(links.len() * capacity),
            polygon_starts: vec![0],
            times: Vec::with_capacity(capacity),
            links,
            ..Self::default()
        }
    }

    /// Number of recorded ticks.
    pub fn ticks(&self) -> usize {
        self.times.len()
    }

    /// Records tick `t` (s): the robot's link poses ([`crate::Robot::link_poses`],
    /// exactly one per link: a robot that gives another count gets its missing
    /// links at the world origin and its extra ones dropped) and its support polygon.
    pub fn record_tick(&mut self, t: f64, robot: &dyn Robot) {
        self.times.push(t);
        if !self.links.is_empty() {
            robot.link_poses(&mut self.scratch);
            self.scratch.resize(self.links.len(), Isometry3::identity());
            self.poses.extend_from_slice(&self.scratch);
        }
        self.polygon_points.extend(robot.support_polygon());
        self.polygon_starts.push(self.polygon_points.len());
    }

    /// Records a push that fired at `t` (s), with what the robot applied.
    pub fn record_push(&mut self, t: f64, push: &Push, applied: Option<AppliedPush>) {
        self.pushes.push(PushMark {
            t,
            push: push.clone(),
            applied,
        });
    }

    /// The links' world poses at tick `i` (in the order of [`SceneSeries::links`];
    /// empty past the last tick or without links).
    pub fn poses(&self, i: usize) -> &[Isometry3<f64>] {
        let n = self.links.len();
        self.poses.get(i * n..(i + 1) * n).unwrap_or(&[])
    }

    /// The true support polygon at tick `i` (world frame, ground plane, m,
    /// counter-clockwise; empty in the air, unknown, or past the last tick).
    pub fn polygon(&self, i: usize) -> &[[f64; 2]] {
        match (self.polygon_starts.get(i), self.polygon_starts.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.polygon_points[a..b],
            _ => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic_robot::SyntheticRobot;

    #[test]
    fn ticks_keep_their_poses_and_polygons_apart() {
        let robot = SyntheticRobot::new(Default::default(), 0.012);
        let links = vec![SceneLink {
            name: "a".into(),
            shapes: Vec::new(),
        }];
        let mut s = SceneSeries::new(links, 2);
        s.record_tick(0.0, &robot);
        s.record_tick(0.012, &robot);
        assert_eq!(s.ticks(), 2);
        // The synthetic robot draws no body: its link is put at the origin.
        assert_eq!(s.poses(1), &[Isometry3::identity()]);
        assert!(s.poses(2).is_empty());
        assert_eq!(s.polygon(0), robot.support_polygon().as_slice());
        assert!(s.polygon(5).is_empty());
    }
}
