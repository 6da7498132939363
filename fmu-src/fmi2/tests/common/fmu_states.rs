//! FMU-state and status helpers on [`crate::common::Fmu`] for the tests of step outcomes and
//! restored states; included with `#[path]` next to `mod common` by the test crates that
//! need them (they call the exported functions of the including crate).
#![allow(dead_code)]

use std::ptr::null_mut;

use fmi2::abi::*;

use crate::common::Fmu;

/// A new FMU state of `fmu`, asserting OK.
#[track_caller]
pub fn get_state(fmu: &Fmu) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live component, valid out pointer.
    assert_eq!(unsafe { crate::fmi2GetFMUstate(fmu.c, &mut s) }, fmi2OK);
    assert!(!s.is_null());
    s
}

pub fn set_state(fmu: &Fmu, s: fmi2FMUstate) -> fmi2Status {
    // SAFETY: live component; the handle is only compared, never dereferenced.
    unsafe { crate::fmi2SetFMUstate(fmu.c, s) }
}

/// The serialized bytes of state `s`, asserting OK.
#[track_caller]
pub fn serialize(fmu: &Fmu, s: fmi2FMUstate) -> Vec<u8> {
    let mut n = 0usize;
    // SAFETY: live component, handle of this instance, valid out pointers/buffer.
    unsafe {
        assert_eq!(crate::fmi2SerializedFMUstateSize(fmu.c, s, &mut n), fmi2OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            crate::fmi2SerializeFMUstate(fmu.c, s, bytes.as_mut_ptr().cast(), n),
            fmi2OK
        );
        bytes
    }
}

pub fn deserialize(fmu: &Fmu, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live component, valid buffer and out pointer.
    let status = unsafe {
        crate::fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
    };
    (status, s)
}

/// The snapshot checksum (FNV-1a 64 over everything before it), recomputed after an edit.
pub fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = bytes.len() - 8;
    let sum = bytes[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    });
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
    bytes
}

/// Positions of the little-endian bytes of `v` in `bytes`.
pub fn find_f64(bytes: &[u8], v: f64) -> Vec<usize> {
    let pat = v.to_le_bytes();
    (0..bytes.len().saturating_sub(7))
        .filter(|&i| bytes[i..i + 8] == pat)
        .collect()
}

pub fn terminated(fmu: &Fmu) -> (fmi2Status, bool) {
    let mut v = -1;
    // SAFETY: live component, valid out pointer.
    let s = unsafe { crate::fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut v) };
    (s, v == fmi2True)
}
