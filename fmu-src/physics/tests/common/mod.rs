//! Helpers shared by the integration tests.
#![allow(dead_code)]

/// SplitMix64: a tiny deterministic PRNG, enough for test inputs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// uniform in [0, 1)
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// log-uniform in [lo, hi]
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

/// Bit pattern of every output field, for bit-identity checks.
pub fn output_bits(o: &sma_physics::Outputs) -> [u64; 7] {
    [
        o.phi_deg.to_bits(),
        o.phi_dot.to_bits(),
        o.xi.to_bits(),
        o.sigma.to_bits(),
        o.force.to_bits(),
        o.t_wire_delayed.to_bits(),
        o.strain.to_bits(),
    ]
}
