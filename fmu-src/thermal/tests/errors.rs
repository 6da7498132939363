//! Bad parameters, inputs and steps are refused with a message, and leave the wire as it was.

use sma_thermal::{Drive, ThermalError, ThermalParams, WireThermal};

fn refused(p: ThermalParams) -> String {
    let err = p.validate().unwrap_err();
    // Compared as text: NaN values make the errors themselves unequal.
    assert_eq!(
        WireThermal::new(p, 23.0).unwrap_err().to_string(),
        err.to_string()
    );
    err.to_string()
}

#[test]
fn defaults_are_valid() {
    ThermalParams::default().validate().unwrap();
}

#[test]
fn bad_parameters_are_named() {
    let d = ThermalParams::default();
    let cases: [(ThermalParams, &str); 11] = [
        (
            ThermalParams { diameter: 0.0, ..d },
            "diameter must be > 0 m",
        ),
        (ThermalParams { length: -1.0, ..d }, "length must be > 0 m"),
        (
            ThermalParams {
                resistivity: f64::NAN,
                ..d
            },
            "resistivity must be finite",
        ),
        (
            ThermalParams {
                convection: 0.0,
                ..d
            },
            "convection coefficient must be > 0",
        ),
        (
            ThermalParams {
                t_ambient: f64::INFINITY,
                ..d
            },
            "ambient temperature must be finite",
        ),
        (
            ThermalParams {
                latent_heat: -1.0,
                ..d
            },
            "latent heat must be >= 0",
        ),
        (
            ThermalParams { a_f: 60.0, ..d },
            "A_s (65.5 degC) must be below A_f (60 degC)",
        ),
        (
            ThermalParams { m_s: 70.0, ..d },
            "M_s (70 degC) must be below A_s",
        ),
        (
            ThermalParams {
                finish_fraction: 1.0,
                ..d
            },
            "finish fraction must lie in (0, 1)",
        ),
        (ThermalParams { i_max: 0.0, ..d }, "i_max must be > 0 A"),
        (
            ThermalParams {
                tau_drive: -0.4,
                ..d
            },
            "tau_drive must be > 0 s",
        ),
    ];
    for (p, expected) in cases {
        let msg = refused(p);
        assert!(msg.contains(expected), "{msg:?} lacks {expected:?}");
    }
}

#[test]
fn bad_initial_temperature_is_refused() {
    let err = WireThermal::new(ThermalParams::default(), f64::NAN).unwrap_err();
    assert!(matches!(
        err,
        ThermalError::NotFinite {
            name: "initial temperature",
            ..
        }
    ));
}

#[test]
fn bad_inputs_and_steps_leave_the_wire_unchanged() {
    let mut wire = WireThermal::new(ThermalParams::default(), 40.0).unwrap();
    wire.advance(Drive::Current(0.1), 0.3).unwrap();
    let before = wire;
    let bad = [
        (Drive::Current(f64::NAN), 1e-3),
        (Drive::Temperature(f64::INFINITY), 1e-3),
        (Drive::Current(0.1), -1e-3),
        (Drive::Temperature(50.0), f64::NAN),
    ];
    for (input, h) in bad {
        let err = wire.advance(input, h).unwrap_err();
        assert!(!err.to_string().is_empty());
        assert_eq!(wire, before, "{input:?}, h = {h}");
    }
}
