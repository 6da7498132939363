"""How far each runner of the three-FMU loop may be from fmpy_master, derived from how it steps.

All runners use the same Jacobi scheme with a one-step delay and the same h. The FMUs
integrate with the h they are given, and use t only for the PID's sample clock, which puts a
sample into a step when it lies before t + h - 1e-6 h (control/src/pid.rs). So a runner can
differ from fmpy_master only through the (t, h) it passes and through what it does at the
start. Per runner:

- ecos: constant h, t accumulated (t += h). The drift from k*h (`accumulated_drift`) is
  3.4e-12 s at most over 20000 steps of 1 ms, far below the PID's 1e-9 s, so every PID
  sample lands in the same step: bit-identical. Bound 0.
- container (fmu-manipulation-toolbox, cosim/container.py): t = nb_steps*h (the same double
  as k*h), constant h, Jacobi, and an initialization that gives the same t = 0 values.
  Bound 0.
- libcosim: t_k = k h_ns / 1e9, h_k = t_{k+1} - t_k, off h by dh (`libcosim_clock_error`,
  2.3e-15 s for 1 ms over 20 s). Each short or long step moves the state along the
  trajectory by at most |dphi/dt|max dh; without any compensation the n steps add up to
  n |dphi/dt|max dh (`libcosim_bound`).
- simulate_ssp: every connector is 0.0 in the first step (cosim/ssp.py). First-order effects,
  added as independent terms (`ssp_bound`):
  A. thermal.T_cmd = 0 for the first step: no current flows for h, after which the driver,
     unclipped and first order, follows the same command sequence one step late. So the
     heating is the reference one delayed by h: |dphi| <= h |dphi/dt|max.
  B. pid.phi = 0 (not phi0) at the PID's first sample: the error is off by phi0 (rad). That
     adds a proportional pulse Kp phi0 held for one sample period Ts, a derivative kick at
     the next sample whose command area is Kd phi0 (Kd phi0/(Tf+Ts), decaying by
     Tf/(Tf+Ts) per sample), and a permanent integrator offset Ki Ts phi0. Through the
     driver's first-order lag tau_d a command pulse of area Q moves the wire by at most
     Q/tau_d, an offset by at most itself: |dT_wire| <= phi0 (Ki Ts + (Kp Ts + Kd)/tau_d),
     and the angle by at most S |dT_wire|, S = max |dphi/dT_wire| along the reference run
     (the quasi-static slope of the transformation, 5.8 deg/K).
  C. finger.T_wire = 0 degC instead of 23 degC for the first step: measured on the finger
     alone, same start values, that one cold step against none (`finger_cold_step_effect`).
  D. accumulated time (t += h): |dphi/dt|max * drift, with no effect on the PID samples.
  The loop's own feedback on these deviations is left out: it is negative feedback, and the
  measured difference stays below the sum.
"""

import numpy as np
from fmpy import read_model_description

from slave_util import Slave, run_steps

from . import system

# control/src/pid.rs: a sample within PID_TOLERANCE * h of a step's end belongs to the next step
PID_TOLERANCE = 1e-6


def max_phi_rate(result):
    """max |dphi/dt| over a run, deg/s."""
    return float(np.max(np.abs(np.diff(result["finger.phi"]) / np.diff(result["time"]))))


def max_slope(result, step_size, min_rate=0.1):
    """S = max |dphi/dT_wire| over the steps where the wire moves faster than min_rate K/s."""
    d_phi = np.diff(result["finger.phi"])
    d_t = np.diff(result["thermal.T_wire"])
    moving = np.abs(d_t) >= min_rate * step_size
    return float(np.max(np.abs(d_phi[moving] / d_t[moving])))


def accumulated_drift(n_steps, step_size):
    """max_k |t_k - k h| for t_k accumulated as t += h (ecos, simulate_ssp), s."""
    t = 0.0
    worst = 0.0
    for k in range(1, n_steps + 1):
        t += step_size
        worst = max(worst, abs(t - k * step_size))
    return worst


def libcosim_clock_error(n_steps, step_size):
    """(max |h_k - h|, max |t_k - k h|) of libcosim's nanosecond clock, s."""
    h_ns = round(step_size * 1e9)
    t = np.arange(n_steps + 1) * h_ns / 1e9
    nominal = np.arange(n_steps + 1) * step_size
    return float(np.max(np.abs(np.diff(t) - step_size))), float(np.max(np.abs(t - nominal)))


def libcosim_bound(reference, n_steps, step_size):
    dh, _ = libcosim_clock_error(n_steps, step_size)
    return n_steps * max_phi_rate(reference) * dh


def parameter(dist, component, name):
    """A parameter as the system runs it: its start value in system.py, else the FMU's."""
    values = system.start_values()[component]
    if name in values:
        return float(values[name])
    md = read_model_description(system.fmu_path(dist, component))
    return float(next(v.start for v in md.modelVariables if v.name == name))


def finger_steps(dist, t_wire, step_size):
    """phi after each step of the finger alone, started with the system's start values, with
    T_wire[k] held during step k."""
    finger = Slave(system.fmu_path(dist, "finger"), "finger-alone", logging_on=False)
    try:
        finger.initialize(0.0, None, **system.start_values()["finger"])
        rows = run_steps(finger, [{"T_wire": t} for t in t_wire], step_size, ["phi"])
    finally:
        finger.close()
    return np.array(rows)[:, 0]


def finger_cold_step_effect(dist, step_size, duration=0.5):
    """max |dphi| of the finger alone, started as in the system, when its T_wire is 0 degC
    for the first step instead of its start temperature (simulate_ssp's first step)."""
    warm = system.start_values()["finger"]["T_wire0"]
    n = int(round(duration / step_size))
    cold = finger_steps(dist, [0.0] + [warm] * (n - 1), step_size)
    held = finger_steps(dist, [warm] * n, step_size)
    return float(np.max(np.abs(cold - held)))


def ssp_terms(reference, dist, n_steps, step_size):
    """The terms A-D of the simulate_ssp bound (module docstring), deg."""
    rate = max_phi_rate(reference)
    phi0 = np.radians(system.start_values()["finger"]["phi0"])
    kp, ki, kd = (parameter(dist, "pid", n) for n in ("Kp", "Ki", "Kd"))
    ts = parameter(dist, "pid", "sample_period")
    tau_d = parameter(dist, "thermal", "tau_drive")
    d_wire = phi0 * (ki * ts + (kp * ts + kd) / tau_d)
    return {
        "A: first step without heating": step_size * rate,
        "B: first PID sample with phi = 0": max_slope(reference, step_size) * d_wire,
        "C: first finger step at 0 degC": finger_cold_step_effect(dist, step_size),
        "D: accumulated time": rate * accumulated_drift(n_steps, step_size),
    }


def ssp_bound(reference, dist, n_steps, step_size):
    return sum(ssp_terms(reference, dist, n_steps, step_size).values())
