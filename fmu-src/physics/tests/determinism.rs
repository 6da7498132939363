//! Determinism and snapshots: same inputs → bit-identical outputs, and a saved state
//! continues bit-identically.

mod common;

use common::{Rng, output_bits};
use sma_physics::{Mode, Params, Plant, SNAPSHOT_VERSION, StateError};

fn random_drive(plant: &mut Plant, rng: &mut Rng, n: usize, trace: &mut Vec<[u64; 7]>) {
    for _ in 0..n {
        let t = if rng.unit() < 0.1 {
            rng.range(20.0, 100.0)
        } else {
            plant.outputs().t_wire_delayed
        };
        let h = rng.log_range(1e-5, 0.05);
        plant.advance(t, h).unwrap();
        trace.push(output_bits(&plant.outputs()));
    }
}

#[test]
fn same_inputs_give_bit_identical_outputs() {
    for mode in [Mode::Dynamic, Mode::QuasiStatic] {
        let mut traces = Vec::new();
        for _ in 0..2 {
            let mut plant = Plant::new(Params::calibrated(), mode, 30.0).unwrap();
            let mut rng = Rng::new(42);
            let mut trace = Vec::new();
            random_drive(&mut plant, &mut rng, 3000, &mut trace);
            traces.push(trace);
        }
        assert_eq!(traces[0], traces[1]);
    }
}

#[test]
fn save_load_continues_bit_identically() {
    for mode in [Mode::Dynamic, Mode::QuasiStatic] {
        let mut p = Params::calibrated();
        p.phi0 = 32.0;
        let mut plant = Plant::new(p, mode, 23.0).unwrap();
        let mut rng = Rng::new(9);
        let mut sink = Vec::new();
        random_drive(&mut plant, &mut rng, 700, &mut sink);
        let mut bytes = Vec::new();
        plant.save(&mut bytes);
        assert!(
            plant.pending_inputs() > 0,
            "the snapshot carries pending delayed inputs"
        );
        let mut restored = Plant::load(&bytes).unwrap();
        let mut again = Vec::new();
        restored.save(&mut again);
        assert_eq!(bytes, again, "save(load(x)) == x");
        let mut clone = plant.clone();
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        let mut r1 = Rng::new(10);
        let mut r2 = Rng::new(10);
        let mut r3 = Rng::new(10);
        random_drive(&mut plant, &mut r1, 2000, &mut a);
        random_drive(&mut restored, &mut r2, 2000, &mut b);
        random_drive(&mut clone, &mut r3, 2000, &mut c);
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(plant.time().to_bits(), restored.time().to_bits());
    }
}

#[test]
fn save_appends() {
    let plant = Plant::new(Params::calibrated(), Mode::Dynamic, 30.0).unwrap();
    let mut out = vec![1, 2, 3];
    plant.save(&mut out);
    assert_eq!(&out[..3], &[1, 2, 3]);
    assert!(Plant::load(&out[3..]).is_ok());
}

#[test]
fn bad_snapshots_are_rejected() {
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 30.0).unwrap();
    plant.advance(80.0, 0.1).unwrap();
    plant.advance(60.0, 0.1).unwrap();
    let mut good = Vec::new();
    plant.save(&mut good);

    for n in 0..good.len() {
        let e = Plant::load(&good[..n]).unwrap_err();
        assert!(
            matches!(e, StateError::Truncated | StateError::BadMagic),
            "{n}: {e:?}"
        );
    }
    let mut long = good.clone();
    long.extend_from_slice(&[0; 5]);
    assert_eq!(
        Plant::load(&long).unwrap_err(),
        StateError::TrailingBytes(5)
    );

    let mut v = good.clone();
    v[8..12].copy_from_slice(&(SNAPSHOT_VERSION + 1).to_le_bytes());
    assert_eq!(
        Plant::load(&v).unwrap_err(),
        StateError::UnsupportedVersion(SNAPSHOT_VERSION + 1)
    );

    let mut m = good.clone();
    m[0] = b'X';
    assert_eq!(Plant::load(&m).unwrap_err(), StateError::BadMagic);

    let mut mode = good.clone();
    mode[12] = 7;
    assert_eq!(Plant::load(&mode).unwrap_err(), StateError::InvalidMode(7));

    // NaN in every f64 slot: parameters and state, then the pending delay entries
    let header = 8 + 4 + 1 + 4;
    let state_end = header + 8 * (sma_physics::N_FIELDS + 7);
    let entries = state_end + 8 + 4;
    assert!(good.len() > entries, "snapshot has pending entries");
    let slots = (header..state_end)
        .step_by(8)
        .chain((entries..good.len()).step_by(8));
    for i in slots {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut b = good.clone();
            b[i..i + 8].copy_from_slice(&bad.to_le_bytes());
            assert!(Plant::load(&b).is_err(), "{bad} at byte {i} accepted");
        }
    }

    // invalid parameters: A_f below A_s (field 5)
    let mut bad = good.clone();
    let off = header + 5 * 8;
    bad[off..off + 8].copy_from_slice(&10.0f64.to_le_bytes());
    match Plant::load(&bad).unwrap_err() {
        StateError::InvalidParams(e) => assert_eq!(e.field, "sma.a_f"),
        e => panic!("{e:?}"),
    }

    // random corruption never panics
    let mut rng = Rng::new(5);
    for _ in 0..5000 {
        let mut b = good.clone();
        let k = (rng.next_u64() % b.len() as u64) as usize;
        b[k] ^= 1 << (rng.next_u64() % 8);
        let _ = std::panic::catch_unwind(|| Plant::load(&b)).expect("no panic");
    }
}
