"""What one closed-loop run is judged by, from its angle and command at every step.

All metrics refer to the last reference segment (the whole run for a single step):
- final_error: phi(stop) - target, deg;
- settling_time: time from the segment's start after which |phi - target| stays within the
  settling band, s; NaN if the angle is outside the band at the end (as
  tests/cosim/closed_loop.settling_time, which measures from t = 0);
- overshoot: how far the angle went past the target in its direction of travel, deg (0 when
  it never crossed it), as tests/cosim/closed_loop.overshoot;
- max_T_cmd: the largest temperature command the plant stepped with, degC: the PID's output
  at t_0 .. t_{n-1} under Jacobi, its output after each of its steps under Gauss-Seidel (the
  finger reads it in the same step). So the value at t = 0 under Gauss-Seidel, which the
  plant never gets, does not count: the container computes it with phi = 0 (its
  initialization cuts the loop before the PID), fmpy with phi = phi0;
- success: settled, and within the study's max_settling_time and max_overshoot if given.
"""

import math

import numpy as np

NAMES = ("final_error", "settling_time", "overshoot", "max_T_cmd")


def compute(phi, t_cmd, step, target, segment_start_step, band, max_settling_time=None,
            max_overshoot=None):
    """The metrics dict (with `success`) of one run; `phi` holds n_steps + 1 values, `t_cmd`
    the n_steps commands the plant stepped with."""
    seg = phi[segment_start_step:]
    outside = np.abs(seg - target) > band
    if outside[-1]:
        settling = math.nan
    else:
        idx = np.nonzero(outside)[0]
        settling = 0.0 if idx.size == 0 else float((idx[-1] + 1) * step)
    start = seg[0]
    if target < start:
        over = max(0.0, float(target - seg.min()))
    else:
        over = max(0.0, float(seg.max() - target))
    success = not math.isnan(settling)
    if success and max_settling_time is not None:
        success = settling <= max_settling_time
    if success and max_overshoot is not None:
        success = over <= max_overshoot
    return {
        "final_error": float(phi[-1] - target),
        "settling_time": settling,
        "overshoot": over,
        "max_T_cmd": float(np.max(t_cmd)),
        "success": bool(success),
    }


def failed():
    """The metrics of a run that did not finish."""
    return {name: math.nan for name in NAMES} | {"success": False}
