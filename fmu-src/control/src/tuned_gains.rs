//! PLACEHOLDER until `cargo run --release -p sma-tune` writes the tuned gains here.
/// proportional gain, degC/rad
pub const KP: f64 = 0.1144;
/// integral gain, degC/(rad·s)
pub const KI: f64 = 7.746;
/// derivative gain, degC·s/rad
pub const KD: f64 = 0.00156;
