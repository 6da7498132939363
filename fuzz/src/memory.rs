//! What a call-sequence driver remembers between calls, for either standard: FMU-state
//! handles (live, freed or of the other instance) and serialized states.

use std::ffi::c_void;
use std::ptr;

use crate::input::Input;

/// FMU-state handles remembered (live, freed or made up).
const MAX_HANDLES: usize = 16;
/// Serialized states remembered for Deserialize and mutation.
const MAX_BLOBS: usize = 4;
/// A made-up FMU-state handle: never returned by any FMU.
const BOGUS_HANDLE: usize = 0x7fff_dead_bee0;

#[derive(Default)]
pub struct Memory {
    handles: Vec<*mut c_void>,
    blobs: Vec<Vec<u8>>,
}

impl Memory {
    /// An FMU-state handle argument: NULL, a remembered one (maybe freed or of the other
    /// instance) or a made-up one.
    pub fn handle(&self, inp: &mut Input) -> *mut c_void {
        match inp.below(8) {
            0 => ptr::null_mut(),
            1 => BOGUS_HANDLE as *mut c_void,
            _ if self.handles.is_empty() => ptr::null_mut(),
            _ => self.handles[inp.below(self.handles.len())],
        }
    }

    pub fn remember(&mut self, h: *mut c_void) {
        if !h.is_null() && !self.handles.contains(&h) {
            if self.handles.len() == MAX_HANDLES {
                self.handles.remove(0);
            }
            self.handles.push(h);
        }
    }

    pub fn remember_blob(&mut self, b: Vec<u8>) {
        if self.blobs.len() == MAX_BLOBS {
            self.blobs.remove(0);
        }
        self.blobs.push(b);
    }

    /// A remembered serialized state (or raw input bytes when there is none yet).
    pub fn blob(&self, inp: &mut Input) -> Vec<u8> {
        if self.blobs.is_empty() || inp.below(8) == 0 {
            inp.bytes(255).to_vec()
        } else {
            self.blobs[inp.below(self.blobs.len())].clone()
        }
    }
}
