//! The per-tick path of `zmp` and `capture_point` does not allocate (with a robot
//! whose kinematics does not allocate). Counted with a global allocator that counts
//! the allocations of the current thread only, so parallel tests do not interfere.

// A counting allocator needs `unsafe impl GlobalAlloc`; it only forwards to System.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use upright_core::{
    AttitudeEstimate, InitContext, InstabilityIndicator, MotionCommand, Observation, Robot,
    SignalLayout,
};
use upright_plugins::capture_point::{CapturePointConfig, CapturePointIndicator};
use upright_plugins::lipm_double::{LipmDouble, LipmParams};
use upright_plugins::zmp::{ZmpConfig, ZmpIndicator};

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn indicators_do_not_allocate_per_tick() {
    let dt = 0.012;
    let mut robot = LipmDouble::new(LipmParams::default());
    let info = robot.info().clone();
    let layout = SignalLayout::default();
    let ids = vec!["x".to_string()];
    let ctx = InitContext {
        plugin_id: "x",
        robot: &info,
        control_dt: dt,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    let mut zmp = ZmpIndicator::new(ZmpConfig::default());
    let mut cp = CapturePointIndicator::new(CapturePointConfig::default());
    zmp.init(&ctx).expect("zmp");
    cp.init(&ctx).expect("cp");
    let mut out_z = vec![0.0; zmp.signal_names().len()];
    let mut out_c = vec![0.0; cp.signal_names().len()];
    // Readings recorded beforehand: the robot double itself allocates its readings.
    let mut ticks = Vec::new();
    for _ in 0..300 {
        let truth = robot.ground_truth();
        ticks.push((robot.readings().clone(), truth));
        robot
            .step(&MotionCommand::walk([0.6, 0.0, 0.2]))
            .expect("step");
    }
    let mut obs = Observation {
        dt,
        ..Observation::default()
    };
    obs.raw = ticks[0].0.clone();
    // The counter sees this thread's allocations.
    let b = allocations();
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > b);
    drop(probe);
    let mut during = 0;
    for (raw, truth) in &ticks {
        obs.raw.clone_from(raw); // same sizes: reuses the buffers
        obs.attitude = Some(AttitudeEstimate {
            roll: truth.roll,
            pitch: truth.pitch,
            ..AttitudeEstimate::default()
        });
        let before = allocations();
        let tz = zmp.update(&obs, &mut out_z);
        let tc = cp.update(&obs, &mut out_c);
        during += allocations() - before;
        assert!(tz.is_finite() && tc.is_finite());
    }
    assert!(cp.estimate().valid);
    assert_eq!(during, 0, "allocations in 300 ticks of zmp + capture_point");
}
