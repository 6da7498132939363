//! `advance`, `outputs`, `save` and `load` do not touch the heap (an FMU's doStep must not
//! allocate when the master forbids memory management). The counting allocator is the FMI
//! layer's (the crate that holds the project's `unsafe`); it is a dev-dependency only.

use fmi2::alloc_count::{CountingAllocator, allocations_during};
use sma_thermal::{Drive, ThermalParams, WireThermal};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn stepping_does_not_allocate() {
    let p = ThermalParams {
        latent_heat_enabled: true,
        ..ThermalParams::default()
    };
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    let ((), n) = allocations_during(|| {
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
    });
    assert_eq!(n, 0);

    // The counter itself works.
    let (_, n) = allocations_during(|| std::hint::black_box(Vec::<u8>::with_capacity(8)));
    assert_eq!(n, 1);
}
