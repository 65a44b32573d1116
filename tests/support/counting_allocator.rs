//! A global allocator that counts the allocations of each thread, for the tests that show a
//! hot path allocates nothing (`tests/no_alloc.rs`, and hull-bevy's, which includes this file).
#![allow(unsafe_code)] // the GlobalAlloc impl below; the crates themselves forbid unsafe code

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

// Counted per thread: libtest's main thread allocates (its table of running tests)
// while the test thread starts, and a global counter would see those allocations
// whenever the scheduler lets the two overlap. A const-initialised `Cell` without a
// destructor needs no allocation and no registration to access.
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with` fails only while the thread is being torn down; nothing to count then.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// How many allocations this thread has made so far.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Allocations made by this thread while `f` runs.
#[allow(dead_code)] // hull-bevy's test counts between systems instead
pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = allocations();
    f();
    allocations() - before
}
