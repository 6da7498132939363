//! FMI 3.0 FMU states on the core's handles and snapshots: get/set/free, serialize →
//! deserialize → continue bit for bit, the FMI 3.0 state restored with the snapshot, and
//! freed, foreign, made-up handles and damaged bytes refused with a message, as FMI 2.0 does.

#[path = "../../fmi2/tests/common/mod.rs"]
mod common;
mod common3;

use std::ptr::null_mut;

use common::{VR_K, VR_STEPS, VR_U, VR_Y};
use common3::Fmu;
use fmi3::abi::*;
use fmi3::state::State;

fmi2::export_fmu!(common::Lag);
fmi3::export_fmu3!(common::Lag);

const H: f64 = 0.01;

fn u(t: f64) -> f64 {
    (3.0 * t).sin()
}

/// `n` steps from `t0`, the input `u(t)` set before each; the output's bits after each.
fn run(fmu: &Fmu, t0: f64, n: usize) -> Vec<u64> {
    (0..n)
        .map(|i| {
            let t = t0 + i as f64 * H;
            assert_eq!(fmu.set_f64(&[VR_U], &[u(t)]), fmi3OK);
            assert_eq!(fmu.step(t, H).0, fmi3OK, "{:?}", fmu.log.take());
            fmu.real(VR_Y).to_bits()
        })
        .collect()
}

#[test]
fn restoring_a_state_continues_bit_identically_and_restores_step_mode() {
    let fmu = Fmu::new();
    assert_eq!(fmu.set_f64(&[VR_K], &[2.5]), fmi3OK);
    fmu.init(0.0, Some(2.0));
    run(&fmu, 0.0, 30);
    let mut s = fmu.get_state();
    let first = run(&fmu, 30.0 * H, 70);
    let steps = fmu.int(VR_STEPS);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, fmi3OK);
    assert_eq!(fmu.state(), Some(State::Terminated));

    assert_eq!(fmu.set_state(s), fmi3OK, "{:?}", fmu.log.take());
    assert_eq!(
        fmu.state(),
        Some(State::StepMode),
        "the FMI 3.0 state comes back too"
    );
    assert_eq!(fmu.real(fmi3::decl3::TIME_VR), 30.0 * H);
    assert_eq!(
        run(&fmu, 30.0 * H, 70),
        first,
        "same bits after fmi3SetFMUState"
    );
    assert_eq!(
        fmu.int(VR_STEPS),
        steps,
        "the model's own state was restored"
    );
    assert_eq!(fmu.free_state(&mut s), fmi3OK);
    assert!(s.is_null(), "FreeFMUState sets the handle to NULL");
}

#[test]
fn serialize_deserialize_continue_is_bit_for_bit_in_another_instance() {
    let a = Fmu::new();
    a.init(0.0, Some(2.0));
    run(&a, 0.0, 40);
    let mut s = a.get_state();
    let bytes = a.serialize(s);
    assert_eq!(a.free_state(&mut s), fmi3OK);

    let b = Fmu::new();
    assert_eq!(b.state(), Some(State::Instantiated));
    let (status, mut restored) = b.deserialize(&bytes);
    assert_eq!(status, fmi3OK, "{:?}", b.log.take());
    assert_eq!(b.set_state(restored), fmi3OK, "{:?}", b.log.take());
    assert_eq!(b.state(), Some(State::StepMode));
    assert_eq!(b.free_state(&mut restored), fmi3OK);
    assert_eq!(run(&a, 40.0 * H, 60), run(&b, 40.0 * H, 60));
    // The serialized form is the core's: an FMI 2.0 instance of the same model reads it.
    let fmu2 = common::Fmu::new("fmi2 twin");
    let mut s2: fmi2::abi::fmi2FMUstate = null_mut();
    // SAFETY: live FMI 2.0 component, valid buffer and out pointer.
    let status =
        unsafe { fmi2DeSerializeFMUstate(fmu2.c, bytes.as_ptr().cast(), bytes.len(), &mut s2) };
    assert_eq!(status, fmi2::abi::fmi2OK);
}

#[test]
fn a_state_of_an_earlier_phase_restores_that_phase() {
    let fmu = Fmu::new();
    let s = fmu.get_state();
    assert_eq!(fmu.enter_init(0.0, None), fmi3OK);
    let in_init = fmu.get_state();
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi3ExitInitializationMode(fmu.c) }, fmi3OK);
    run(&fmu, 0.0, 5);
    assert_eq!(fmu.set_state(in_init), fmi3OK);
    assert_eq!(fmu.state(), Some(State::InitializationMode));
    assert_eq!(fmu.set_state(s), fmi3OK);
    assert_eq!(fmu.state(), Some(State::Instantiated));
    fmu.init(0.0, None);
    assert_eq!(run(&fmu, 0.0, 3).len(), 3);
}

#[test]
fn a_state_restores_an_instance_out_of_error() {
    let fmu = Fmu::new();
    fmu.init(0.0, None);
    let s = fmu.get_state();
    assert_eq!(fmu.step(5.0, H).0, fmi3Error, "wrong communication point");
    assert_eq!(fmu.state(), Some(State::Error));
    assert_eq!(fmu.set_state(s), fmi3OK, "{:?}", fmu.log.take());
    assert_eq!(fmu.state(), Some(State::StepMode));
    assert_eq!(run(&fmu, 0.0, 2).len(), 2);
}

#[test]
fn get_fmu_state_overwrites_a_given_handle() {
    let fmu = Fmu::new();
    fmu.init(0.0, None);
    let mut s = fmu.get_state();
    let before = s;
    run(&fmu, 0.0, 10);
    let y = fmu.real(VR_Y);
    // SAFETY: live instance, valid pointer to one of its handles.
    assert_eq!(unsafe { fmi3GetFMUState(fmu.c, &mut s) }, fmi3OK);
    assert_eq!(s, before, "the same handle, now holding t = 10 H");
    run(&fmu, 10.0 * H, 10);
    assert_eq!(fmu.set_state(s), fmi3OK);
    assert_eq!(fmu.real(VR_Y), y);
    let mut null: fmi3FMUState = null_mut();
    assert_eq!(fmu.free_state(&mut null), fmi3OK, "freeing NULL is a no-op");
}

#[test]
fn a_freed_handle_is_refused_even_when_its_slot_comes_back() {
    let fmu = Fmu::new();
    fmu.init(0.0, None);
    let mut s = fmu.get_state();
    let stale = s;
    assert_eq!(fmu.free_state(&mut s), fmi3OK);
    for _ in 0..20 {
        let mut newer = fmu.get_state();
        assert_ne!(
            newer, stale,
            "a freed handle's value is never handed out again"
        );
        assert_eq!(fmu.free_state(&mut newer), fmi3OK);
    }
    let _live = fmu.get_state();
    assert_eq!(fmu.set_state(stale), fmi3Error);
    fmu.log.expect(fmi3Error, &["fmi3SetFMUState", "was freed"]);
}

#[test]
fn handles_of_another_instance_and_made_up_ones_are_refused() {
    let a = Fmu::new();
    let b = Fmu::new();
    let own = b.get_state();
    let theirs = a.get_state();
    assert_eq!(b.set_state(theirs), fmi3Error);
    b.log.expect(
        fmi3Error,
        &["fmi3SetFMUState", "belongs to another instance"],
    );
    let c = Fmu::new();
    for forged in [1usize, 0xdead_beef, usize::MAX] {
        let h = std::ptr::without_provenance_mut(forged);
        assert_eq!(c.set_state(h), fmi3Error);
        c.log.expect(fmi3Error, &["not created by this instance"]);
        let mut n = 0;
        // SAFETY: live instance, valid out pointer; the handle is only decoded.
        assert_eq!(
            unsafe { fmi3SerializedFMUStateSize(Fmu::new().c, h, &mut n) },
            fmi3Error
        );
    }
    assert_eq!(
        b.state(),
        Some(State::Error),
        "a refused restore is an error"
    );
    assert_eq!(
        b.set_state(own),
        fmi3OK,
        "its own state restores b, out of Error"
    );
    assert_eq!(b.state(), Some(State::Instantiated));
}

#[test]
fn damaged_serialized_states_are_refused_with_a_message() {
    let a = Fmu::new();
    a.init(0.0, None);
    run(&a, 0.0, 10);
    let s = a.get_state();
    let bytes = a.serialize(s);
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("truncated", bytes[..bytes.len() / 2].to_vec(), "truncated"),
        (
            "flipped",
            {
                let mut b = bytes.clone();
                let mid = b.len() / 2;
                b[mid] ^= 1;
                b
            },
            "checksum",
        ),
        ("appended", [bytes.as_slice(), &[0]].concat(), "trailing"),
        ("empty", Vec::new(), "truncated"),
    ];
    for (what, damaged, needle) in cases {
        let b = Fmu::new();
        let (status, h) = b.deserialize(&damaged);
        assert_eq!(status, fmi3Error, "{what}");
        assert!(h.is_null(), "{what}: no handle for refused bytes");
        b.log
            .expect(fmi3Error, &["fmi3DeserializeFMUState", needle]);
    }
}

#[test]
fn pointer_and_size_mistakes_are_errors_not_crashes() {
    let fmu = Fmu::new();
    let s = fmu.get_state();
    // SAFETY: live instance; the NULL pointers are what is under test.
    unsafe {
        assert_eq!(fmi3GetFMUState(fmu.c, null_mut()), fmi3Error);
        assert_eq!(fmi3FreeFMUState(fmu.c, null_mut()), fmi3Error);
        assert_eq!(fmi3SerializedFMUStateSize(fmu.c, s, null_mut()), fmi3Error);
        let mut buf = [0u8; 4];
        assert_eq!(
            fmi3SerializeFMUState(fmu.c, s, buf.as_mut_ptr(), 4),
            fmi3Error
        );
    }
    fmu.log
        .expect(fmi3Error, &["fmi3SerializeFMUState", "size = 4"]);
}
