//! The wire's state as bytes, for FMU-state snapshots and serialisation.
//!
//! Layout (little-endian, 32 bytes): tag `b"SMAT"`, version u32 = 1, then T (degC),
//! ξ and the current (A) as f64. The parameters are not included: the FMU owns them as
//! variables and restores them itself; the state is meaningless without them anyway.

use crate::{ThermalError, WireThermal};

/// Length of a saved state, bytes.
pub const STATE_LEN: usize = 32;
const TAG: [u8; 4] = *b"SMAT";
const VERSION: u32 = 1;

impl WireThermal {
    /// The dynamic state; restoring it with [`WireThermal::load`] into a wire with the same
    /// parameters continues bit for bit.
    pub fn save(&self) -> [u8; STATE_LEN] {
        let mut out = [0u8; STATE_LEN];
        out[0..4].copy_from_slice(&TAG);
        out[4..8].copy_from_slice(&VERSION.to_le_bytes());
        out[8..16].copy_from_slice(&self.t.to_le_bytes());
        out[16..24].copy_from_slice(&self.xi.to_le_bytes());
        out[24..32].copy_from_slice(&self.current.to_le_bytes());
        out
    }

    /// Replaces the dynamic state; on error the wire is left unchanged.
    pub fn load(&mut self, bytes: &[u8]) -> Result<(), ThermalError> {
        if bytes.len() != STATE_LEN {
            return Err(ThermalError::StateLength {
                expected: STATE_LEN,
                got: bytes.len(),
            });
        }
        if bytes[0..4] != TAG {
            return Err(ThermalError::StateTag);
        }
        let version = u32::from_le_bytes(word(bytes, 4));
        if version != VERSION {
            return Err(ThermalError::StateVersion(version));
        }
        let t = f64::from_le_bytes(word(bytes, 8));
        let xi = f64::from_le_bytes(word(bytes, 16));
        let current = f64::from_le_bytes(word(bytes, 24));
        if !t.is_finite() {
            return Err(ThermalError::StateValue {
                name: "temperature",
                value: t,
            });
        }
        if !(0.0..=1.0).contains(&xi) {
            return Err(ThermalError::StateValue {
                name: "martensite fraction",
                value: xi,
            });
        }
        if !current.is_finite() {
            return Err(ThermalError::StateValue {
                name: "current",
                value: current,
            });
        }
        self.t = t;
        self.xi = xi;
        self.current = current;
        Ok(())
    }
}

/// `N` bytes from `at`; the caller checked the length.
fn word<const N: usize>(bytes: &[u8], at: usize) -> [u8; N] {
    let mut w = [0u8; N];
    w.copy_from_slice(&bytes[at..at + N]);
    w
}
