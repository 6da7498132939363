"""The three-FMU closed loop of issue #5 (cosim/system.py) on fmpy, libcosim and ecos.

SmaPid -> SmaWireThermal (driver mode) -> SmaFinger (delay 0) -> SmaPid, from rest at ambient
(32 deg, 23 degC) to phi_ref = 10 deg, h = 1 ms, 20 s, default gains.

What the loop must do (measured with fmpy_master, h = 1 ms): the finger reaches 10 deg and
stays. It is within +-0.5 deg from 2.0 s on, crosses 10 deg at 3.1 s and ends at 9.934 deg
(0.066 deg past the reference; the README table holds the latest run's value): once past it, only cooling below M_s could bring it back, so
the hysteresis holds it there while the integrator slowly lowers T_cmd (74.17 -> 74.10 degC).
Asserted: |phi(20 s) - 10| <= 0.3 deg (the closed-loop tolerance of sma-model §5),
overshoot <= 0.1 deg, within +-0.5 deg by 3 s. Checked to fail when the physics is wrong: with
the finger's 0.4 s delay kept on top of the thermal FMU the angle ends at 8.99 deg (1.01 deg
overshoot); with the thermal FMU out of driver mode the finger never moves from 32 deg.

How closely the masters must agree, derived from their stepping schemes (module docstrings of
fmpy_master, libcosim_master, ecos_master; computed by cosim/bounds.py):
- All three are Jacobi with a one-step delay, with the same h, and initialize with one routing
  pass per FMU; the FMUs get the same inputs in the same order. The FMUs integrate with the h
  they are given and use t only for the PID's sample clock, which places a sample in a step
  when it lies before t + h - 1e-6 h (control/src/pid.rs). So a master can differ only
  through the (t, h) it passes.
- ecos passes the constant h and accumulates t += h. Its drift from k*h, computed by replaying
  that sum, is at most 3.4e-12 s over the 20000 steps, far below the PID's 1e-6 h = 1e-9 s, so every
  sample falls in the same step: same (h, samples) as fmpy_master, hence bit-identical
  results. Bound: 0, asserted exactly (measured: 0).
- libcosim keeps time in integer nanoseconds and passes t_k = k h_ns / 1e9 and
  h_k = t_{k+1} - t_k, so h_k is off h by dh <= 2.3e-15 s (computed from that representation
  over the run); t_k stays within 3.6e-15 s of k*h, again far inside the PID's tolerance. A
  step that is dh long or short moves the state along the trajectory by at most
  |dphi/dt|max * dh; with no compensation at all the n steps add up to
  n * |dphi/dt|max * dh = 20000 * 99 deg/s * 2.3e-15 s = 4.6e-9 deg. That is the bound on
  |phi_libcosim - phi_fmpy| (measured: 2.2e-13 deg: the short and long steps do compensate).
"""

import numpy as np
import pytest

from cosim import bounds, system
from cosim.closed_loop import overshoot, settling_time
from cosim.three_fmu_loop import README_TABLE, run
from readme_table import README, section

STOP = system.STOP_TIME
STEP = system.STEP_SIZE
PHI_REF = system.PHI_REF_DEG
N_STEPS = int(round(STOP / STEP))
PID_TOLERANCE = bounds.PID_TOLERANCE


@pytest.fixture(scope="module")
def results(dist, tmp_path_factory):
    out = tmp_path_factory.mktemp("three_fmu_loop")
    return {m: run(m, dist, out, PHI_REF, STOP, STEP) for m in ("fmpy", "libcosim", "ecos")}


@pytest.mark.parametrize("master", ["fmpy", "libcosim", "ecos"])
def test_every_master_runs_the_whole_loop(results, master):
    r = results[master]
    assert len(r) == N_STEPS + 1
    assert r["time"][-1] == pytest.approx(STOP)
    assert r["finger.phi"][0] == pytest.approx(system.START_ANGLE_DEG, abs=1e-9), "starts at 32 deg"
    assert r["thermal.T_wire"][0] == system.AMBIENT_DEGC, "the wire starts at ambient"
    assert np.max(r["thermal.i_wire"]) > 0.1, "the driver heats the wire"


@pytest.mark.parametrize("master", ["fmpy", "libcosim", "ecos"])
def test_the_loop_reaches_the_reference(results, master):
    r = results[master]
    final = r["finger.phi"][-1]
    assert abs(final - PHI_REF) <= 0.3, f"final angle {final:.4f} deg"
    assert overshoot(r, PHI_REF) <= 0.1
    settled = settling_time(r, PHI_REF, band=0.5)
    assert settled is not None and settled <= 3.0, f"within 0.5 deg from {settled} s"


def test_the_thermal_path_follows_the_command(results):
    # driver mode: the wire tracks T_cmd (first order, tau_d = 0.4 s) once the loop settles
    r = results["fmpy"]
    late = r["time"] >= 10.0
    assert np.max(np.abs(r["thermal.T_wire"][late] - r["pid.T_cmd"][late])) <= 0.05


def test_ecos_time_drift_stays_inside_the_pid_sample_tolerance():
    drift = bounds.accumulated_drift(N_STEPS, STEP)
    assert drift < 1e-2 * PID_TOLERANCE * STEP, f"accumulated time drifts by {drift:.3g} s"


def test_ecos_is_bit_identical_to_fmpy(results):
    for col in system.RECORD_COLUMNS:
        assert np.array_equal(results["ecos"][col], results["fmpy"][col]), col


def test_libcosim_agrees_with_fmpy_within_its_clock_bound(results):
    _, dt = bounds.libcosim_clock_error(N_STEPS, STEP)
    assert dt < 1e-2 * PID_TOLERANCE * STEP, "libcosim's t_k must not move a PID sample"
    bound = bounds.libcosim_bound(results["fmpy"], N_STEPS, STEP)
    diff = np.max(np.abs(results["libcosim"]["finger.phi"] - results["fmpy"]["finger.phi"]))
    assert 0 < bound < 1e-7, f"bound {bound:.3g} deg"
    assert diff <= bound, f"max |phi_libcosim - phi_fmpy| = {diff:.3g} deg > bound {bound:.3g} deg"


@pytest.mark.parametrize("master", ["fmpy", "libcosim", "ecos"])
def test_the_readme_table_holds_this_run(results, master):
    # The README's runner table is written by three_fmu_loop.py --readme; a change to the models
    # that moves the final angle must come with a fresh table.
    rows = [line for line in section(README.read_text(encoding="utf-8"), README_TABLE).splitlines()
            if line.startswith(f"| `{master}` |")]
    assert len(rows) == 1, f"no row for {master} in the README table {README_TABLE!r}"
    cell = rows[0].split("|")[3].strip()
    measured = f"{results[master]['finger.phi'][-1]:.4f}°"
    assert cell == measured, (
        f"README says phi(20 s) = {cell} for {master}, this run gives {measured}: "
        "run .venv/bin/python tests/cosim/three_fmu_loop.py --readme")
