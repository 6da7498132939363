"""SmaWireThermal.fmu alone, through fmpy: a constant current into the default wire.

The lumped heat balance (docs/model.md, "Wire heat transfer"), without latent heat:

    m c dT/dt = i^2 R - G (T - T_amb),   A = pi d^2/4, m = rho A L, R = rho_e L / A, G = h pi d L

has, for a constant i from T(0) = T0, the solution

    T(t) = T_ss + (T0 - T_ss) exp(-t/tau),   T_ss = T_amb + i^2 R / G,   tau = m c / G = rho c d / (4 h).

The FMU integrates constant-current steps exactly (T <- T_ss + (T - T_ss) exp(-h/tau)), so it
must match this to rounding, far inside the 1e-6 relative asked here. The analytic curve is
computed from the FMU's own parameter start values, read from its modelDescription.xml, so a
changed default moves both sides. Separately, the defaults must give the numbers of the notes:
about 91-92 degC at 153 mA in still air (92.25 degC with h = 137 W/(m2 K); the note's 91.5 degC
uses h at 91.5 degC, 137.9) and a time constant of about 1 s (0.985 s).
"""

import math
import os

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

CURRENT_A = 0.153
STOP = 10.0  # about 10 time constants


@pytest.fixture(scope="module")
def thermal(dist):
    return os.path.join(dist, "SmaWireThermal.fmu")


@pytest.fixture(scope="module")
def params(thermal):
    """Parameter start values of the FMU, by name."""
    md = read_model_description(thermal)
    return {v.name: float(v.start) for v in md.modelVariables
            if v.causality == "parameter" and v.type == "Real"}


def lumped(p):
    """Area, resistance, convective conductance and heat capacity of the wire."""
    d, length = p["d_wire"], p["L_wire"]
    area = math.pi * d * d / 4.0
    resistance = p["resistivity"] * length / area
    conductance = p["h_conv"] * math.pi * d * length
    heat_capacity = p["density"] * area * length * p["heat_capacity"]
    return area, resistance, conductance, heat_capacity


def steady_temperature(p, current):
    _, resistance, conductance, _ = lumped(p)
    return p["T_ambient"] + current ** 2 * resistance / conductance


def time_constant(p):
    _, _, conductance, heat_capacity = lumped(p)
    return heat_capacity / conductance


def analytic(p, current, t):
    t_ss = steady_temperature(p, current)
    return t_ss + (p["T_wire0"] - t_ss) * np.exp(-t / time_constant(p))


@pytest.fixture(scope="module", params=[1e-3, 1e-2], ids=["h=1ms", "h=10ms"])
def run(request, thermal):
    result = simulate_fmu(thermal, stop_time=STOP, output_interval=request.param,
                          start_values={"current": CURRENT_A},
                          output=["T_wire", "i_wire", "power", "resistance"])
    return result


def test_defaults_give_the_notes_steady_state_and_time_constant(params):
    t_ss = steady_temperature(params, CURRENT_A)
    tau = time_constant(params)
    assert 91.0 <= t_ss <= 93.0, f"T_ss(153 mA) = {t_ss:.3f} degC"
    assert t_ss == pytest.approx(92.25, abs=0.01), "docs/model.md: T_ss = 92.25 degC"
    assert 0.95 <= tau <= 1.05, f"tau = {tau:.4f} s"
    assert tau == pytest.approx(params["density"] * params["heat_capacity"] * params["d_wire"]
                                / (4 * params["h_conv"]), rel=1e-12), "tau = rho c d / (4 h)"
    assert params["T_wire0"] == params["T_ambient"] == 23.0, "the wire starts at ambient"


def test_temperature_matches_the_lumped_ode_solution(run, params):
    t = run["time"]
    expected = analytic(params, CURRENT_A, t)
    rel = np.max(np.abs(run["T_wire"] - expected) / np.abs(expected))
    assert rel <= 1e-6, f"largest relative difference {rel:.2e}"
    # the run covers the whole rise: it starts at ambient and ends at the steady state
    assert run["T_wire"][0] == params["T_wire0"]
    assert run["T_wire"][-1] == pytest.approx(steady_temperature(params, CURRENT_A), rel=1e-4)


def test_time_constant_is_the_63_percent_point(run, params):
    tau = time_constant(params)
    t_ss, t0 = steady_temperature(params, CURRENT_A), params["T_wire0"]
    rise = (run["T_wire"] - t0) / (t_ss - t0)
    t_63 = np.interp(1.0 - math.exp(-1.0), rise, run["time"])
    step = run["time"][1] - run["time"][0]
    assert abs(t_63 - tau) <= step, f"63 % at {t_63:.4f} s, tau = {tau:.4f} s"


def test_current_resistance_and_power_outputs(run, params):
    _, resistance, _, _ = lumped(params)
    after_first_step = slice(1, None)  # outputs describe the last step; none before the first
    assert np.all(run["i_wire"][after_first_step] == CURRENT_A)
    assert run["resistance"][-1] == pytest.approx(resistance, rel=1e-12)
    assert np.allclose(run["power"][after_first_step], CURRENT_A ** 2 * resistance, rtol=1e-12, atol=0)
