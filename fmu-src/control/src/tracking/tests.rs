//! The tracking controller's memory: a snapshot taken at any instant continues bit for bit,
//! and a state the controller produced is always accepted back.

use sma_physics::{Mode, Params, Plant};

use super::snapshot::{StateReader, StateWriter};
use super::step_loop::nominal as model;
use super::{Tracking, TrackingInputs, TrackingParams};
use crate::tracking_schedule::POINTS;

/// A snapshot as a list of numbers.
#[derive(Default)]
struct Words(Vec<u64>);

impl StateWriter for Words {
    fn f64(&mut self, v: f64) {
        self.0.push(v.to_bits());
    }
    fn u64(&mut self, v: u64) {
        self.0.push(v);
    }
    fn bool(&mut self, v: bool) {
        self.0.push(u64::from(v));
    }
}

struct Cursor<'a>(&'a [u64]);

impl StateReader for Cursor<'_> {
    fn f64(&mut self) -> Result<f64, String> {
        self.u64().map(f64::from_bits)
    }
    fn u64(&mut self) -> Result<u64, String> {
        let (first, rest) = self.0.split_first().ok_or("truncated")?;
        self.0 = rest;
        Ok(*first)
    }
    fn bool(&mut self) -> Result<bool, String> {
        match self.u64()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err("not a bool".into()),
        }
    }
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// Everything a step publishes, as bits.
fn outputs(c: &Tracking) -> [u64; 7] {
    [
        c.output().to_bits(),
        c.last().feedforward.to_bits(),
        c.last().feedback.to_bits(),
        c.predicted_angle().to_bits(),
        c.delay().to_bits(),
        c.state().load.to_bits(),
        c.measurements().sigma().to_bits(),
    ]
}

/// A loop that exercises every part of the memory: a plant with another delay, other
/// kinetics and a pre-strain the model does not know, noise, a load step, a moving
/// reference after a staircase, irregular communication steps (on and off the 10 ms grid).
struct Run {
    c: Tracking,
    plant: Plant,
    seed: u64,
    t: f64,
}

impl Run {
    fn new() -> Run {
        let mut p = model();
        p.delay = 0.55;
        p.sma.a_s -= 1.5;
        p.sma.m_f += 2.0;
        p.phi0 = 30.0;
        let declared = Params {
            phi0: 20.0,
            t_phi0: 33.0,
            ..model()
        };
        Run {
            c: Tracking::new(TrackingParams::default(), &POINTS, declared, 23.0, 0.0)
                .expect("controller"),
            plant: Plant::new(p, Mode::Dynamic, 23.0).expect("plant"),
            seed: 99,
            t: 0.0,
        }
    }

    fn reference(t: f64) -> f64 {
        match t {
            t if t < 3.0 => 12.0,
            t if t < 6.0 => 22.0,
            t => 16.0 + 5.0 * (0.6 * t).sin(),
        }
    }

    /// One communication step of a random length (0.3 to 25 ms).
    fn step(&mut self) -> [u64; 7] {
        let h = 3e-4 + 0.025 * lcg(&mut self.seed);
        let u = lcg(&mut self.seed).max(1e-300);
        let noise =
            0.05 * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * lcg(&mut self.seed)).cos();
        if self.t > 4.0 && self.plant.params().finger.load_torque == 0.0 {
            let mut p = *self.plant.params();
            p.finger.load_torque = 1.2e-3;
            self.plant.set_params(p).expect("load");
        }
        let inputs = TrackingInputs {
            phi_ref_deg: Run::reference(self.t),
            phi_deg: self.plant.outputs().phi_deg + noise,
            wire_deg: f64::NAN,
        };
        let cmd = self.c.advance(self.t, h, inputs).expect("step");
        self.plant.advance(cmd, h).expect("plant");
        self.t += h;
        outputs(&self.c)
    }
}

#[test]
fn a_snapshot_at_any_instant_continues_bit_for_bit() {
    let mut run = Run::new();
    let mut seed = 2026u64;
    let (mut checked, mut in_doubt) = (0, 0);
    while run.t < 25.0 {
        // a snapshot at a random instant, then 150 steps of both
        let skip = (lcg(&mut seed) * 100.0) as usize;
        for _ in 0..skip {
            run.step();
        }
        in_doubt += usize::from(run.c.state().heat_doubt);
        let mut w = Words::default();
        run.c.save(&mut w);
        let mut copy = Run {
            c: Tracking::load(
                *run.c.params(),
                &POINTS,
                *run.c.model_params(),
                23.0,
                &mut Cursor(&w.0),
            )
            .expect("a state the controller produced is accepted"),
            plant: run.plant.clone(),
            seed: run.seed,
            t: run.t,
        };
        let mut again = Words::default();
        copy.c.save(&mut again);
        assert_eq!(w.0, again.0, "save(load(x)) = x at t = {}", run.t);
        for _ in 0..150 {
            assert_eq!(run.step(), copy.step(), "at t = {}", run.t);
        }
        checked += 1;
    }
    assert!(checked >= 8, "{checked} instants");
    // the worst-case lift's memory (caution.rs) was in the state at some of them
    assert!(
        in_doubt >= 1,
        "no snapshot while a heating branch was in doubt"
    );
    // the run went through what it should exercise
    let s = run.c.state();
    assert!(s.load.abs() > 0.0 && s.learnt_phi0.is_finite());
    assert!(
        (run.c.delay() - 0.4).abs() > 0.05,
        "delay {}",
        run.c.delay()
    );
}

#[test]
fn a_damaged_or_foreign_state_is_refused() {
    let mut run = Run::new();
    for _ in 0..400 {
        run.step();
    }
    let mut w = Words::default();
    run.c.save(&mut w);
    let load = |words: &[u64]| {
        Tracking::load(
            *run.c.params(),
            &POINTS,
            *run.c.model_params(),
            23.0,
            &mut Cursor(words),
        )
    };
    assert!(load(&w.0).is_ok());
    assert!(load(&w.0[..w.0.len() - 1]).is_err(), "truncated");
    let mut other_version = w.0.clone();
    other_version[0] = 1;
    assert!(load(&other_version).is_err(), "version");
    // a delay estimate outside [delay_min, delay_max]
    let tight = TrackingParams {
        delay_max: 0.45,
        ..*run.c.params()
    };
    let e = Tracking::load(
        tight,
        &POINTS,
        *run.c.model_params(),
        23.0,
        &mut Cursor(&w.0),
    );
    assert!(e.is_err(), "delay estimate {} beyond 0.45", run.c.delay());
}
