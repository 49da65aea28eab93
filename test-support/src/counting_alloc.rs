//! A global allocator that counts the allocations of the current thread, for tests
//! that a per-tick path does not allocate. Each test binary that uses it declares
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: upright_test_support::CountingAllocator = upright_test_support::CountingAllocator;
//! ```
//!
//! and compares [`allocations`] before and after the code under test. Counted per
//! thread, so tests running in parallel do not see each other's allocations.

// A global allocator needs `unsafe impl GlobalAlloc`; this one only forwards to
// `System` and counts.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting each `alloc` and `realloc` of the calling thread.
pub struct CountingAllocator;

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// thread-local `Cell` that does not allocate (`try_with`: during thread teardown the
// allocation is simply not counted).
unsafe impl GlobalAlloc for CountingAllocator {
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

/// Allocations (and reallocations) made by the current thread so far, if the test
/// binary's global allocator is [`CountingAllocator`] (else 0).
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}
