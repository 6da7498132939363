//! `advance` and `outputs` never touch the heap, in either mode, with or without delay-line
//! overflow (an FMU's doStep must not allocate). The counting allocator is the FMI layer's
//! (the crate that holds the project's `unsafe`); it is a dev-dependency only.

use sma_physics::{Mode, Params, Plant};

#[global_allocator]
static ALLOCATOR: fmi2::alloc_count::CountingAllocator = fmi2::alloc_count::CountingAllocator;

fn count<F: FnOnce()>(f: F) -> u64 {
    fmi2::alloc_count::allocations_during(f).1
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
