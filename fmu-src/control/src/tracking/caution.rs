//! The worst-case completion for a plant whose transformation temperatures are uncertain
//! (`branch_uncertainty`, docs/model.md "Outside the tuned envelope").
//!
//! With the plant's A_s and A_f anywhere within ±u of the model's, a heating move planned on
//! the model errs by the branch's shift, and near A_s one kelvin of it moves the finger ≈3°.
//! Erring short costs one more move along the branch; erring long costs a reversal (lowering
//! a finger lifted too high needs a cooling below the M-curve, and the heating again), which
//! no 4 s budget survives. The first heating is still planned on the model (a nominal plant
//! must settle in one move, issue #9), but once the plant has shown that its heating branch
//! is not the model's (a look that moved the learnt offset by more than `doubt_shift`, or a
//! move that failed to transform it), and until two observed points have fitted its rate, a
//! heating move goes to the temperature at which the plant **that transforms the most**,
//! among those consistent with the prior and with what was observed, reaches the wanted
//! fraction: the coldest such temperature. No plant in that set overshoots; the others fall
//! short, and the look after the move gives the second point that fits the rate.
//!
//! Only the heating branch: a cooling move after a lift is a correction of a few tenths of a
//! degree, and planned on the worst case it creeps (each step a delay and a look): on issue
//! #9's spread of 100 plants, cautious cooling left 6 of them unsettled at 4 s (94/100, the
//! target is 99/100), cautious heating alone none.
//!
//! What is known of the branch is a set of (onset, rate) pairs (A_s + β_A and k_A):
//! - the prior: onset within ±u of the model's, finish (where the fraction reaches the
//!   finish fraction) within ±u of the model's, rate within the learnt-rate bounds;
//! - the last observed point of the branch, with the observed fraction's tolerance;
//! - the hottest temperature that failed to transform the plant from the fraction it rests
//!   at, since that point.
//!
//! In (1/rate, onset) every piece of that is a half-plane and the temperature reached is
//! linear: a two-variable linear programme, solved exactly at the crossings of its lines.

use super::Tracking;
use super::inverse::Move;

/// A heating branch: at temperature x (°C) the fraction is f = min(1, exp(−k (x − a))) with
/// onset a, rate k > 0 and finish e = a + ln(1/p)/k (p the finish fraction).
#[derive(Clone, Copy, Debug)]
pub struct Prior {
    /// onset bounds (low, high), °C
    pub a: (f64, f64),
    /// finish bounds, °C
    pub e: (f64, f64),
    /// rate bounds, 1/°C
    pub k: (f64, f64),
    /// ln(1/finish fraction)
    pub lp: f64,
}

/// What has been seen of the branch.
#[derive(Clone, Copy, Debug, Default)]
pub struct Seen {
    /// an observed point (x °C, f) with its fraction's tolerance
    pub point: Option<(f64, f64, f64)>,
    /// the fraction the plant rests at (f), and a position (°C) up to which it stayed there
    /// (within the tolerance)
    pub rest: f64,
    /// that position, °C (None: the plant has not been seen at rest along this branch)
    pub bound: Option<f64>,
}

/// The smallest position at which a branch consistent with the prior and `seen` reaches the
/// remaining fraction `f_target`; without the prior if nothing in it fits what was seen,
/// None if not even that.
///
/// With w = 1/k every constraint is a line in (w, a): a ≥ c + d·w or a ≤ c + d·w (the
/// onset's bounds; the finish, a + ln(1/p)·w; a point, a = x + ln f·w; the rest fraction,
/// held up to the bound: a ≥ b + ln(rest)·w), and the
/// position reached, a − ln(f_target)·w, is linear too: a two-variable linear programme,
/// whose minimum lies where two of the lines cross or at a bound of w.
pub fn worst_position(prior: &Prior, seen: &Seen, f_target: f64) -> Option<f64> {
    search(prior, seen, f_target, true).or_else(|| search(prior, seen, f_target, false))
}

/// A line a = c + d·w.
type Line = (f64, f64);

/// At most four lines of one side (the prior's two, a point's, the rest bound's), held on the
/// stack: the search runs in the 10 ms sample while a heating branch is in doubt, and the
/// sample allocates nothing.
#[derive(Clone, Copy)]
struct Lines {
    lines: [Line; 4],
    n: usize,
}

impl Lines {
    const EMPTY: Lines = Lines {
        lines: [(0.0, 0.0); 4],
        n: 0,
    };

    fn push(&mut self, l: Line) {
        // the callers push at most four lines per side (see the type's doc)
        if let Some(slot) = self.lines.get_mut(self.n) {
            *slot = l;
            self.n += 1;
        }
    }

    fn as_slice(&self) -> &[Line] {
        &self.lines[..self.n]
    }
}

fn search(prior: &Prior, seen: &Seen, f_target: f64, with_prior: bool) -> Option<f64> {
    let (k_lo, k_hi) = prior.k;
    if !(k_lo > 0.0 && k_hi >= k_lo && f_target > 0.0) {
        return None;
    }
    let (w_lo, w_hi) = (1.0 / k_hi, 1.0 / k_lo);
    let ln_target = f_target.min(1.0).ln();
    let ln_rest = seen.rest.clamp(1e-12, 1.0).ln();
    let mut lower = Lines::EMPTY;
    let mut upper = Lines::EMPTY;
    if with_prior {
        lower.push((prior.a.0, 0.0));
        lower.push((prior.e.0, -prior.lp));
        upper.push((prior.a.1, 0.0));
        upper.push((prior.e.1, -prior.lp));
    }
    if let Some((x, f, tol)) = seen.point {
        lower.push((x, (f - tol).max(1e-12).ln()));
        if f + tol < 1.0 {
            upper.push((x, (f + tol).ln()));
        }
    }
    if let Some(b) = seen.bound {
        lower.push((b, ln_rest));
    }
    let (lower, upper) = (lower.as_slice(), upper.as_slice());
    if lower.is_empty() {
        return None;
    }
    let at = |l: &Line, w: f64| l.0 + l.1 * w;
    let feasible_min = |w: f64| -> Option<f64> {
        let lo = lower
            .iter()
            .map(|l| at(l, w))
            .fold(f64::NEG_INFINITY, f64::max);
        let hi = upper.iter().map(|l| at(l, w)).fold(f64::INFINITY, f64::min);
        // a little slack for the round-off of the crossing points
        (lo <= hi + 1e-9 * (1.0 + lo.abs())).then_some(lo)
    };
    let lines = || lower.iter().chain(upper);
    // the bounds of w, then every crossing of two lines inside them
    let crossings = lines().enumerate().flat_map(|(i, l1)| {
        lines().skip(i + 1).filter_map(move |l2| {
            let w = (l2.0 - l1.0) / (l1.1 - l2.1);
            (l1.1 != l2.1 && w > w_lo && w < w_hi).then_some(w)
        })
    });
    [w_lo, w_hi]
        .into_iter()
        .chain(crossings)
        .filter_map(|w| feasible_min(w).map(|a| a - ln_target * w))
        .reduce(f64::min)
}

impl Tracking {
    /// The prior of the heating branch: onset A_s and finish A_f within ±`branch_uncertainty`
    /// of the model's, the rate within the bounds the observer's fit clamps to
    /// ([1/r, r] times the model's, r = `rate_ratio_max`).
    fn heating_prior(&self) -> Prior {
        let sma = &self.model_params.sma;
        let u = self.params.branch_uncertainty;
        Prior {
            a: (sma.a_s - u, sma.a_s + u),
            e: (sma.a_f - u, sma.a_f + u),
            k: self.model.kin.heating_bounds(),
            lp: -sma.finish_fraction.ln(),
        }
    }

    /// The coldest temperature at which a plant consistent with the prior and with what was
    /// observed of its heating branch reaches the fraction `xi_target`, °C; None if nothing
    /// is consistent.
    fn worst_heating_temperature(&self, xi_target: f64) -> Option<f64> {
        let s = &self.state;
        let tol = self.params.xi_tolerance;
        let seen = Seen {
            point: s
                .heat_point
                .0
                .is_finite()
                .then_some((s.heat_point.0, s.heat_point.1, tol)),
            rest: (s.xi_observed - tol).max(0.0),
            bound: s.heat_miss.is_finite().then_some(s.heat_miss),
        };
        worst_position(&self.heating_prior(), &seen, xi_target)
    }

    /// Step 5 with `branch_uncertainty`: a heating move along a branch in doubt goes no
    /// further than the plant that transforms the most would need (the module's doc). Past a
    /// temperature that failed, it goes at least `miss_step` further (the worst case alone
    /// would creep by tenths of a kelvin, each a delay and a look); a move shorter than
    /// `caution_min` in ξ is planned on the fit (erring on it costs little, and a cautious
    /// temperature at which the model would not transform holds the loop still), and so is
    /// any move once the learnt offset lies beyond the prior's ±`branch_uncertainty` (the
    /// prior is not this plant's: an unmodelled heat path, say, that the observer reads as
    /// kinetics, where the worst case would creep a kelvin per look).
    pub(super) fn cautious(&self, mv: Move) -> Move {
        let s = &self.state;
        match mv {
            Move::Heat { t, xi }
                if s.heat_doubt
                    && (self.model.xi_now - xi).abs() > self.params.caution_min
                    && self.model.kin.beta_a.abs() <= self.params.branch_uncertainty =>
            {
                match self.worst_heating_temperature(xi) {
                    // heat_miss is NaN until a heating failed: f64::max then keeps w
                    Some(w) => Move::Heat {
                        t: t.min(w.max(s.heat_miss + self.params.miss_step)),
                        xi,
                    },
                    None => mv,
                }
            }
            _ => mv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prior() -> Prior {
        let lp = 100f64.ln();
        let k0 = lp / 25.0;
        Prior {
            a: (61.5, 69.5),
            e: (86.5, 94.5),
            k: (k0 / 3.0, 3.0 * k0),
            lp,
        }
    }

    #[test]
    fn with_nothing_seen_the_coldest_corner_of_the_prior_transforms_most() {
        let x = worst_position(
            &prior(),
            &Seen {
                rest: 1.0,
                ..Seen::default()
            },
            0.585,
        )
        .expect("feasible");
        // A_s 61.5, A_f 86.5: rate ln 100 / 25
        let expect = 61.5 - 0.585f64.ln() / (100f64.ln() / 25.0);
        assert!((x - expect).abs() < 1e-9, "{x} vs {expect}");
    }

    #[test]
    fn a_bound_narrows_it() {
        let seen = Seen {
            rest: 1.0,
            bound: Some(65.4),
            ..Seen::default()
        };
        let x = worst_position(&prior(), &seen, 0.585).expect("feasible");
        // onset at 65.4 or later, the steepest rate the finish bound allows: A_f 86.5
        let k = 100f64.ln() / (86.5 - 65.4);
        let expect = 65.4 - 0.585f64.ln() / k;
        assert!((x - expect).abs() < 1e-9, "{x} vs {expect}");
    }

    /// Overshoot (deg) and time from which the finger stays within ±0.5° of 20° (s) for
    /// a plant whose A_s is 3 °C above the model's, delay 0.4 s, Gauss-Seidel at 1 ms.
    fn hot_plant_step(params: crate::tracking::TrackingParams) -> (f64, f64) {
        use crate::tracking::step_loop::{nominal, overshoot, settled_from, step_response};
        let mut plant = nominal();
        plant.sma.a_s += 3.0;
        let phi = step_response(params, plant, 20.0, 6.0);
        (overshoot(&phi, 20.0), settled_from(&phi, 20.0, 0.5))
    }

    #[test]
    fn a_branch_found_elsewhere_is_completed_without_overshoot() {
        let cautious = crate::tracking::TrackingParams::default();
        let (overshoot, settled) = hot_plant_step(cautious);
        assert!(overshoot <= 1.0, "overshoot {overshoot} deg");
        assert!(settled <= 4.0, "settled from {settled} s");
        // planned on the learnt fit, the completing move lifts the finger too far
        let on_fit = crate::tracking::TrackingParams {
            branch_uncertainty: 0.0,
            ..cautious
        };
        let (overshoot, _) = hot_plant_step(on_fit);
        assert!(
            overshoot > 2.0,
            "overshoot {overshoot} deg without the worst case"
        );
    }
}
