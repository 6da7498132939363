//! `advance`, `outputs`, `save` and `load` do not touch the heap (an FMU's doStep must not
//! allocate when the master forbids memory management).

use sma_thermal::{Drive, ThermalParams, WireThermal};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    /// Allocations made by this thread while counting; other test threads do not count.
    static COUNT: Cell<Option<usize>> = const { Cell::new(None) };
}

struct Counting;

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

#[test]
fn stepping_does_not_allocate() {
    let p = ThermalParams {
        latent_heat_enabled: true,
        ..ThermalParams::default()
    };
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    COUNT.with(|c| c.set(Some(0)));
    for k in 0..2000 {
        let input = if k < 1000 {
            Drive::Temperature(80.0)
        } else {
            Drive::Current(0.1)
        };
        wire.advance(input, 7e-3).unwrap();
        std::hint::black_box(wire.outputs());
    }
    let saved = wire.save();
    wire.load(&saved).unwrap();
    let n = COUNT.with(|c| c.replace(None)).unwrap();
    assert_eq!(n, 0);

    // The counter itself works.
    COUNT.with(|c| c.set(Some(0)));
    std::hint::black_box(Vec::<u8>::with_capacity(8));
    assert_eq!(COUNT.with(|c| c.replace(None)), Some(1));
}
