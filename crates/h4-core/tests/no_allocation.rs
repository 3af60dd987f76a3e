//! A plant step allocates nothing: the simulation's cost per step is arithmetic only, and a
//! long run cannot grow the heap. Counted by a global allocator wrapper.
#![allow(clippy::unwrap_used, clippy::expect_used)]
// A counting allocator needs `unsafe impl GlobalAlloc`; it forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use h4_core::{
    AdeptCycle, ControllerKind, DVec3, Params, PlatePose, PlateTrajectory, Robot, SimConfig,
    Simulation, WorkingMode,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count only on the thread under test (the test harness may allocate on its own).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds GlobalAlloc's contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same layout, as the caller guarantees for `alloc`.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing() {
    for controller in ControllerKind::ALL {
        let config = SimConfig {
            controller,
            ..SimConfig::default()
        };
        let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
        let mut sim = Simulation::new(Params::default(), config, trajectory).unwrap();
        sim.step().unwrap();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let mut steps = 0;
        COUNTING.with(|c| c.set(true));
        let result = sim.advance(1.68, |_| steps += 1);
        COUNTING.with(|c| c.set(false));
        result.unwrap();
        let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert!(steps > 1000, "{steps}");
        assert_eq!(
            during, 0,
            "{controller:?}: {during} allocations in {steps} steps"
        );
    }
}

/// Listing every assembly mode works in fixed-size arrays: nothing on the heap, whatever θ.
#[test]
fn listing_assembly_modes_allocates_nothing() {
    let robot = Robot::new(Params::default()).unwrap();
    let pose = PlatePose::new(DVec3::new(0.08, -0.05, -0.48), 0.7);
    let theta = robot
        .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
        .unwrap();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let listed = robot.assembly_modes(theta).map(|m| m.len());
    let refused = robot.assembly_modes(theta * f64::NAN).is_err();
    COUNTING.with(|c| c.set(false));
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(listed, Ok(4));
    assert!(refused);
    assert_eq!(during, 0, "{during} allocations");
}
