//! `advance` and `outputs` never touch the heap, in either mode, with or without delay-line
//! overflow (an FMU's doStep must not allocate). The counting allocator is test-only.

use sma_physics::{Mode, Params, Plant};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    /// Allocations made by this thread while counting; other test threads do not count.
    static COUNT: Cell<Option<usize>> = const { Cell::new(None) };
}

struct Counting;

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get().map(|n| n + 1)));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn count<F: FnOnce()>(f: F) -> usize {
    COUNT.with(|c| c.set(Some(0)));
    f();
    COUNT.with(|c| c.replace(None)).unwrap_or(usize::MAX)
}

#[test]
fn stepping_does_not_allocate() {
    for mode in [Mode::Dynamic, Mode::QuasiStatic] {
        let mut plant = Plant::new(Params::calibrated(), mode, 23.0).unwrap();
        let n = count(|| {
            for k in 0..3000 {
                let t = if (k / 300) % 2 == 0 {
                    90.0
                } else {
                    40.0 + k as f64 * 1e-3
                };
                plant.advance(t, 1e-3 + 1e-4 * (k % 7) as f64).unwrap();
                std::hint::black_box(plant.outputs());
            }
            // past the capacity: a change every 1e-5 s merges entries, still in place
            for k in 0..8000 {
                plant.advance(50.0 + k as f64 * 1e-3, 1e-5).unwrap();
            }
            let mut p = *plant.params();
            p.finger.damping_ratio = 0.3;
            plant.set_params(p).unwrap();
            let _ = plant.advance(f64::NAN, 1e-3);
        });
        assert!(plant.delay_merges() > 0);
        assert_eq!(n, 0, "{mode:?}");
    }
    // the counter itself works
    assert!(count(|| drop(std::hint::black_box(vec![1u8; 16]))) > 0);
}
