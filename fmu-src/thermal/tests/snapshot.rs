//! save/load: a restored wire continues bit for bit; malformed bytes are refused.

use sma_thermal::{Drive, STATE_LEN, ThermalParams, WireThermal};

fn params() -> ThermalParams {
    ThermalParams {
        latent_heat_enabled: true,
        ..ThermalParams::default()
    }
}

/// A run that crosses saturation, the band and both drive modes.
fn segment(wire: &mut WireThermal, steps: usize) -> Vec<u64> {
    let mut trace = Vec::with_capacity(steps);
    for k in 0..steps {
        let input = if k % 700 < 350 {
            Drive::Temperature(85.0)
        } else {
            Drive::Current(0.05)
        };
        wire.advance(input, 3e-3).unwrap();
        let out = wire.outputs();
        trace.extend([
            out.t_wire.to_bits(),
            out.current.to_bits(),
            wire.xi().to_bits(),
        ]);
    }
    trace
}

#[test]
fn restored_state_continues_bit_identically() {
    let mut a = WireThermal::new(params(), 23.0).unwrap();
    segment(&mut a, 1000);
    let saved = a.save();
    assert_eq!(saved.len(), STATE_LEN);
    let continued = segment(&mut a, 1500);

    let mut b = WireThermal::new(params(), 60.0).unwrap();
    b.load(&saved).unwrap();
    assert_eq!(segment(&mut b, 1500), continued);
}

#[test]
fn runs_are_deterministic() {
    let mut a = WireThermal::new(params(), 23.0).unwrap();
    let mut b = WireThermal::new(params(), 23.0).unwrap();
    assert_eq!(segment(&mut a, 2000), segment(&mut b, 2000));
}

#[test]
fn malformed_states_are_refused() {
    let mut wire = WireThermal::new(params(), 30.0).unwrap();
    let good = wire.save();
    let with = |at: usize, bytes: &[u8]| {
        let mut s = good;
        s[at..at + bytes.len()].copy_from_slice(bytes);
        s
    };
    let mut long = good.to_vec();
    long.push(0);
    let cases: [(&[u8], &str); 8] = [
        (&good[..STATE_LEN - 1], "truncated"),
        (&long, "trailing bytes"),
        (&[], "truncated"),
        (&with(0, b"XXXX"), "not a saved sma-thermal state"),
        (&with(4, &2u32.to_le_bytes()), "unsupported version 2"),
        (&with(8, &f64::NAN.to_le_bytes()), "invalid temperature"),
        (
            &with(16, &1.5f64.to_le_bytes()),
            "invalid martensite fraction",
        ),
        (&with(24, &f64::INFINITY.to_le_bytes()), "invalid current"),
    ];
    let before = wire;
    for (bytes, expected) in cases {
        let msg = wire.load(bytes).unwrap_err().to_string();
        assert!(msg.contains(expected), "{msg:?} lacks {expected:?}");
        assert_eq!(wire, before);
    }
}
