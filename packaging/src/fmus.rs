//! THE FMU TABLE: every FMU `cargo run --release -p packaging` builds, in one place.
//!
//! A new FMU is one more entry here: its cdylib package, its declaration and GUID from
//! `sma_models`, and the assumptions its documentation/index.html states.

use fmi2::decl::ModelDecl;

/// One FMU to build and package.
pub struct Fmu {
    /// cargo package of the FMU's cdylib crate
    pub package: &'static str,
    pub decl: &'static ModelDecl,
    /// `fmi2::decl::guid(decl)`, as compiled into the library
    pub guid: &'static [u8; 39],
    /// the "Assumptions" section of documentation/index.html (blank lines separate paragraphs)
    pub assumptions: &'static str,
}

const FINGER_ASSUMPTIONS: &str = "\
The single-degree-of-freedom link of the paper's haptic finger, moved by SMA wires whose \
temperature T_wire is the input. The wire responds to its temperature after the transport \
delay `delay`. The angle phi is measured below the horizontal, positive down.

Every modelling choice and every correction to the paper is documented in docs/model.md \
of the sma-fmu sources.";

const PID_ASSUMPTIONS: &str = "\
A sampled PID acting on e = phi - phi_ref (in rad), with a filtered derivative on the \
measurement (no derivative kick on reference steps) and conditional-integration \
anti-windup. Its output is a wire-temperature command held between its limits; samples \
fall on a fixed grid independent of the master's communication steps. Gains are tuned by \
LQR via LMIs (sma-tune).";

const THERMAL_ASSUMPTIONS: &str = "\
A lumped (single-temperature) model of the SMA wire: Joule heating against convection to \
the ambient air. Its output is the wire temperature that drives SmaFinger's T_wire.";

pub fn fmus() -> [Fmu; 3] {
    let (finger, finger_guid) = (&sma_models::finger::DECL, &sma_models::finger::GUID);
    let (pid, pid_guid) = (&sma_models::pid::DECL, &sma_models::pid::GUID);
    let (thermal, thermal_guid) = (&sma_models::thermal::DECL, &sma_models::thermal::GUID);
    [
        Fmu {
            package: "sma-finger",
            decl: finger,
            guid: finger_guid,
            assumptions: FINGER_ASSUMPTIONS,
        },
        Fmu {
            package: "sma-pid",
            decl: pid,
            guid: pid_guid,
            assumptions: PID_ASSUMPTIONS,
        },
        Fmu {
            package: "sma-wire-thermal",
            decl: thermal,
            guid: thermal_guid,
            assumptions: THERMAL_ASSUMPTIONS,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_entries_are_consistent() {
        let fmus = fmus();
        let expected = [
            ("sma-finger", "SmaFinger"),
            ("sma-pid", "SmaPid"),
            ("sma-wire-thermal", "SmaWireThermal"),
        ];
        for (fmu, (package, id)) in fmus.iter().zip(expected) {
            assert_eq!(fmu.package, package);
            assert_eq!(fmu.decl.model_identifier, id);
            assert_eq!(*fmu.guid, fmi2::decl::guid(fmu.decl), "{id}");
            model_description::check(fmu.decl).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
