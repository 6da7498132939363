//! STAND-INS until `sma_models` exports the real declarations. Delete this file once the
//! table in `fmus.rs` names `sma_models::{finger, pid, thermal}::{DECL, GUID}`.
//!
//! They let packaging compile and be tested; packaging with them fails at the GUID check,
//! by design, because no FMU library contains a stand-in's GUID.

use fmi2::decl::{ModelDecl, guid};
use model_description::sample::{FINGER_LIKE, PID_LIKE, THERMAL_LIKE};

static FINGER_GUID: [u8; 39] = guid(&FINGER_LIKE);
static PID_GUID: [u8; 39] = guid(&PID_LIKE);
static THERMAL_GUID: [u8; 39] = guid(&THERMAL_LIKE);

pub fn finger() -> (&'static ModelDecl, &'static [u8; 39]) {
    (&FINGER_LIKE, &FINGER_GUID)
}

pub fn pid() -> (&'static ModelDecl, &'static [u8; 39]) {
    (&PID_LIKE, &PID_GUID)
}

pub fn thermal() -> (&'static ModelDecl, &'static [u8; 39]) {
    (&THERMAL_LIKE, &THERMAL_GUID)
}
