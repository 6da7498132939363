//! The PID defaults file must hold exactly what the tuner computes now.

use sma_physics::Params;
use sma_tune::default_design::{default_design, describe};
use sma_tune::gains_file::{default_path, parse, render};

mod written {
    // The file as the PID FMU crate compiles it.
    include!("../../control/src/tuned_gains.rs");
}

#[test]
fn defaults_file_equals_the_current_design() {
    let now = default_design(&Params::calibrated()).unwrap().gains;
    let compiled = sma_tune::PidGains {
        kp: written::KP,
        ki: written::KI,
        kd: written::KD,
    };
    let diff = compiled.max_rel_diff(&now);
    assert!(
        diff <= 1e-9,
        "tuned_gains.rs is stale by {diff:e}: run `cargo run --release -p sma-tune`"
    );
    let text = std::fs::read_to_string(default_path()).unwrap();
    assert_eq!(parse(&text), Some(compiled));
}

#[test]
fn rendering_round_trips_exactly() {
    let d = default_design(&Params::calibrated()).unwrap();
    let text = render(&d.gains, &describe(&d));
    assert_eq!(parse(&text), Some(d.gains));
    assert!(text.contains("°C/rad") && text.contains("°C/(rad·s)") && text.contains("°C·s/rad"));
}
