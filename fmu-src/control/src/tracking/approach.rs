//! The cautious first move (`approach_margin`, docs/model.md "The tracking strategy").
//!
//! The inverse is built on the model's branches; a plant whose transformation curves sit
//! elsewhere (A_s..M_f ±2 °C) lands off the target by up to several degrees on its first move
//! along a branch, before the observer has seen where that branch is. Erring short costs a
//! second heating (or cooling) along the same branch; erring long costs a reversal: lowering
//! a finger lifted too high needs a cooling below the M-curve. So a move along a branch the
//! observer has not seen aims `approach_margin` short of the reference, holds that aim until
//! the observer has looked at the plant after the move arrived, and is then completed on the
//! learnt branch.

use super::{Move, Tracking};

impl Tracking {
    /// The cautious first move: along a branch the observer has not seen the plant move on,
    /// aim `approach_margin` short of `phi_ref` (erring short costs a second heating or
    /// cooling along the same branch, erring long a reversal across the band), and hold that
    /// aim until the observer has looked at the plant after the move arrived; the move is
    /// then completed on the learnt branch. A move shorter than the margin goes straight.
    pub(super) fn approach(&mut self, ts: f64, mv: Move, phi_ref: f64) -> Move {
        let m = &self.model;
        let s = &mut self.state;
        let (aim, unseen) = match mv {
            Move::Heat { .. } => (
                phi_ref + self.params.approach_margin,
                s.heat_point.0.is_nan(),
            ),
            Move::Cool { .. } => (
                phi_ref - self.params.approach_margin,
                s.cool_point.0.is_nan(),
            ),
            Move::Hold(_) => return mv,
        };
        // a short move is waiting until the observer has looked after it reached the plant
        let arrival = s.approach_at + m.delay_samples * self.params.sample_period;
        let pending = s.approach_at > f64::NEG_INFINITY && s.last_observation <= arrival;
        let short = self.inverse.solve(&m.kin, m.xi_now, aim);
        let same_kind = std::mem::discriminant(&short) == std::mem::discriminant(&mv);
        if same_kind && unseen {
            s.approach_at = ts;
            short
        } else if matches!(short, Move::Hold(_)) && pending {
            short
        } else {
            mv
        }
    }
}

#[cfg(test)]
mod tests;
