//! Versioned little-endian encoding of a [`Plant`], for FMU state save/restore.
//!
//! Layout (version 1):
//! ```text
//! magic "SMAPLANT" | version u32 | mode u8 (0 dynamic, 1 quasi-static)
//! n_params u32 | n_params × f64 (Params::to_array order)
//! time f64 | time_lo f64 | phi f64 | omega f64 | xi f64
//! delayed_now f64 | last_input f64 | merges u64 | pending u32 | pending × (due f64, value f64)
//! ```
//! Everything needed to continue bit-identically is stored; derived constants are
//! recomputed from the parameters, which is exact because they are pure functions of them.

use std::fmt;

use crate::delay::{DELAY_CAPACITY, DelayLine, Entry};
use crate::integrate::MechState;
use crate::model::Model;
use crate::params::{FIELDS, N_FIELDS, ParamError, Params};
use crate::plant::{Mode, Plant, T_MAX, T_MIN};

const MAGIC: &[u8; 8] = b"SMAPLANT";
/// Current snapshot format version.
pub const SNAPSHOT_VERSION: u32 = 1;

/// Why a snapshot was rejected.
#[derive(Clone, Debug, PartialEq)]
pub enum StateError {
    /// does not start with the snapshot magic
    BadMagic,
    /// written by an unknown format version
    UnsupportedVersion(u32),
    /// ends early
    Truncated,
    /// this many bytes follow the snapshot
    TrailingBytes(usize),
    /// unknown mode byte
    InvalidMode(u8),
    /// a stored number is NaN or infinite
    NonFinite(&'static str),
    /// the stored parameters do not validate
    InvalidParams(ParamError),
    /// the stored values contradict each other
    Inconsistent(&'static str),
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateError::BadMagic => write!(f, "not an sma-physics plant snapshot"),
            StateError::UnsupportedVersion(v) => {
                write!(
                    f,
                    "unsupported snapshot version {v} (expected {SNAPSHOT_VERSION})"
                )
            }
            StateError::Truncated => write!(f, "snapshot is truncated"),
            StateError::TrailingBytes(n) => write!(f, "snapshot has {n} trailing bytes"),
            StateError::InvalidMode(m) => write!(f, "snapshot has unknown mode byte {m}"),
            StateError::NonFinite(what) => write!(f, "snapshot value {what} is not finite"),
            StateError::InvalidParams(e) => write!(f, "snapshot parameters rejected: {e}"),
            StateError::Inconsistent(what) => write!(f, "inconsistent snapshot: {what}"),
        }
    }
}

impl std::error::Error for StateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StateError::InvalidParams(e) => Some(e),
            _ => None,
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], StateError> {
        let (head, rest) = self
            .bytes
            .split_at_checked(N)
            .ok_or(StateError::Truncated)?;
        self.bytes = rest;
        <[u8; N]>::try_from(head).map_err(|_| StateError::Truncated)
    }
    fn u8(&mut self) -> Result<u8, StateError> {
        Ok(self.take::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn f64(&mut self, what: &'static str) -> Result<f64, StateError> {
        let v = f64::from_le_bytes(self.take()?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(StateError::NonFinite(what))
        }
    }
}

fn temperature(v: f64, what: &'static str) -> Result<f64, StateError> {
    if (T_MIN..=T_MAX).contains(&v) {
        Ok(v)
    } else {
        Err(StateError::Inconsistent(what))
    }
}

impl Plant {
    /// Appends the snapshot of this plant to `out`.
    pub fn save(&self, out: &mut Vec<u8>) {
        let pending = self.delay.len();
        out.reserve(8 + 4 + 1 + 4 + 8 * N_FIELDS + 8 * 5 + 8 * 3 + 4 + 16 * pending);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&SNAPSHOT_VERSION.to_le_bytes());
        out.push(match self.mode {
            Mode::Dynamic => 0,
            Mode::QuasiStatic => 1,
        });
        out.extend_from_slice(&(N_FIELDS as u32).to_le_bytes());
        for v in self.params.to_array() {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in [
            self.time,
            self.time_lo,
            self.mech.phi,
            self.mech.omega,
            self.xi,
            self.delay.current(),
            self.delay.last_input(),
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&self.delay.merges().to_le_bytes());
        out.extend_from_slice(&(pending as u32).to_le_bytes());
        for i in 0..pending {
            let e = self.delay.get(i);
            out.extend_from_slice(&e.due.to_le_bytes());
            out.extend_from_slice(&e.value.to_le_bytes());
        }
    }

    /// Rebuilds a plant from [`Plant::save`] output (exactly one snapshot, nothing more).
    pub fn load(bytes: &[u8]) -> Result<Plant, StateError> {
        let mut r = Reader { bytes };
        if &r.take::<8>().map_err(|_| StateError::BadMagic)? != MAGIC {
            return Err(StateError::BadMagic);
        }
        let version = r.u32()?;
        if version != SNAPSHOT_VERSION {
            return Err(StateError::UnsupportedVersion(version));
        }
        let mode = match r.u8()? {
            0 => Mode::Dynamic,
            1 => Mode::QuasiStatic,
            m => return Err(StateError::InvalidMode(m)),
        };
        if r.u32()? as usize != N_FIELDS {
            return Err(StateError::Inconsistent("parameter count"));
        }
        let mut a = [0.0; N_FIELDS];
        for (v, info) in a.iter_mut().zip(FIELDS.iter()) {
            *v = r.f64(info.name)?;
        }
        let params = Params::from_array(&a);
        params.validate().map_err(StateError::InvalidParams)?;
        let time = r.f64("time")?;
        let time_lo = r.f64("time_lo")?;
        let phi = r.f64("phi")?;
        let omega = r.f64("omega")?;
        let xi = r.f64("xi")?;
        let current = temperature(
            r.f64("delayed temperature")?,
            "delayed temperature out of range",
        )?;
        let last_input = temperature(r.f64("last input")?, "last input out of range")?;
        let merges = r.u64()?;
        let pending = r.u32()? as usize;
        if pending > DELAY_CAPACITY {
            return Err(StateError::Inconsistent(
                "more pending inputs than the delay line holds",
            ));
        }
        if time < 0.0 || time + time_lo != time {
            return Err(StateError::Inconsistent("time negative or not normalised"));
        }
        let model = Model::new(&params);
        let (lo, hi) = (model.kin.xi_cooling(current), model.kin.xi_heating(current));
        if !(xi >= lo && xi <= hi) {
            return Err(StateError::Inconsistent("xi outside the major loop"));
        }
        let mut entries = Vec::with_capacity(pending);
        let mut prev = time;
        for _ in 0..pending {
            let due = r.f64("delay entry time")?;
            let value = temperature(
                r.f64("delay entry value")?,
                "delay entry value out of range",
            )?;
            if !(due > prev && due <= time + params.delay) {
                return Err(StateError::Inconsistent(
                    "delay entries not increasing within one delay window",
                ));
            }
            prev = due;
            entries.push(Entry { due, value });
        }
        if !r.bytes.is_empty() {
            return Err(StateError::TrailingBytes(r.bytes.len()));
        }
        let newest = entries.last().map_or(current, |e| e.value);
        if newest != last_input {
            return Err(StateError::Inconsistent(
                "last input differs from the newest delayed value",
            ));
        }
        let delay = DelayLine::from_parts(current, last_input, merges, &entries)
            .ok_or(StateError::Inconsistent("delay line"))?;
        Ok(Plant {
            params,
            mode,
            model,
            time,
            time_lo,
            mech: MechState { phi, omega },
            xi,
            delay,
        })
    }
}
