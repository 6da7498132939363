//! Gain schedule of the tracking feedback over the 15 Table I linearisations.
//!
//! `sma-tune` designs one LQR-via-LMI gain per Table I point (8 on the heating branch, 7 on
//! the cooling branch) and writes them to `tracking_schedule.rs`. The controller picks the
//! branch its internal model is moving along and interpolates linearly in ξ between the two
//! neighbouring points of that branch (clamped at its ends).

/// One scheduled design point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SchedulePoint {
    /// true: a heating-branch point, false: a cooling-branch point
    pub heating: bool,
    /// Table I temperature of the point, °C
    pub t0: f64,
    /// ξ on that branch at `t0`
    pub xi: f64,
    /// proportional gain, °C/rad
    pub kp: f64,
    /// integral gain, °C/(rad·s)
    pub ki: f64,
    /// derivative gain, °C·s/rad
    pub kd: f64,
}

/// Interpolated gains (°C/rad, °C/(rad·s), °C·s/rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
}

/// Gains for a model at fraction `xi` moving along the heating (`heating` = true) or
/// cooling branch: linear in ξ between the branch's two points that bracket it, the nearest
/// point's gains outside them. No gains (all 0) if the branch has no point.
pub fn gains_at(points: &[SchedulePoint], heating: bool, xi: f64) -> Gains {
    let mut below: Option<&SchedulePoint> = None;
    let mut above: Option<&SchedulePoint> = None;
    for p in points.iter().filter(|p| p.heating == heating) {
        if p.xi <= xi && below.is_none_or(|b| p.xi > b.xi) {
            below = Some(p);
        }
        if p.xi >= xi && above.is_none_or(|a| p.xi < a.xi) {
            above = Some(p);
        }
    }
    match (below, above) {
        (Some(b), Some(a)) if a.xi > b.xi => {
            let w = (xi - b.xi) / (a.xi - b.xi);
            Gains {
                kp: b.kp + w * (a.kp - b.kp),
                ki: b.ki + w * (a.ki - b.ki),
                kd: b.kd + w * (a.kd - b.kd),
            }
        }
        (Some(p), _) | (None, Some(p)) => gains_of(p),
        (None, None) => Gains {
            kp: 0.0,
            ki: 0.0,
            kd: 0.0,
        },
    }
}

fn gains_of(p: &SchedulePoint) -> Gains {
    Gains {
        kp: p.kp,
        ki: p.ki,
        kd: p.kd,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(heating: bool, xi: f64, kp: f64) -> SchedulePoint {
        SchedulePoint {
            heating,
            t0: 0.0,
            xi,
            kp,
            ki: 2.0 * kp,
            kd: 0.0,
        }
    }

    #[test]
    fn interpolates_on_the_chosen_branch_and_clamps() {
        let pts = [
            pt(true, 1.0, 1.0),
            pt(true, 0.5, 3.0),
            pt(true, 0.0, 5.0),
            pt(false, 0.0, -1.0),
            pt(false, 1.0, -3.0),
        ];
        assert_eq!(gains_at(&pts, true, 0.75).kp, 2.0);
        assert_eq!(gains_at(&pts, true, 1.2).kp, 1.0);
        assert_eq!(gains_at(&pts, true, -0.1).kp, 5.0);
        assert_eq!(gains_at(&pts, true, 0.25).ki, 8.0);
        assert_eq!(gains_at(&pts, false, 0.5).kp, -2.0);
        assert_eq!(gains_at(&[], false, 0.5).kp, 0.0);
    }
}
