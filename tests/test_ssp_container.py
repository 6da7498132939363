"""The three-FMU loop as artefacts, both generated from cosim/system.py: an SSP 1.0 package run
by fmpy's simulate_ssp (cosim/ssp.py), and an fmu-manipulation-toolbox container FMU run by
fmpy's simulate_fmu (cosim/container.py). Each is compared with the scripted fmpy_master run
of the same system, h = 1 ms, 20 s, phi_ref = 10 deg.

Bounds (derivations in cosim/bounds.py and in the module docstrings of ssp.py/container.py):
- Container: its runtime steps the embedded FMUs Jacobi-style with internal step = outer step
  = h, passes t = nb_steps*h (the double fmpy_master passes as k*h) and the constant h, and
  its initialization, with the loop cut at the finger, gives the same t = 0 values. So the
  same FMU calls with the same arguments: bound 0, asserted bit for bit (measured: 0).
  The cut matters: cut at the PID, the PID initializes with phi = 0 (the link buffer), and
  T_cmd(0) is Kp*phi0 = 0.0639 degC lower; asserted, so a runtime change shows up here.
- simulate_ssp: every connector starts at 0.0, so the first step runs with pid.phi = 0,
  thermal.T_cmd = 0 and finger.T_wire = 0 degC; afterwards it is the same Jacobi scheme, with
  accumulated time. Bound = A + B + C + D (cosim/bounds.py): one step of heating missed
  (h |dphi/dt|max = 0.099 deg), the PID's first sample seeing phi = 0 (integrator offset
  Ki Ts phi0 plus two pulses, through the slope S = 5.8 deg/K: 0.271 deg), the finger's one
  cold step (0.009 deg, measured on the finger alone) and the drift of t += h (3e-10 deg):
  0.379 deg. Measured: 0.289 deg, at 0.85 s, where the finger moves fastest; 0.023 deg at
  20 s. The first step itself is checked to be exactly what the quirk predicts.
"""

import math
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.validation import validate_fmu
import fmpy.ssp.ssd as fmpy_ssd
from lxml import etree

from cosim import bounds, container, ssp, system
from cosim.three_fmu_loop import max_difference, run

STOP = system.STOP_TIME
STEP = system.STEP_SIZE
N_STEPS = int(round(STOP / STEP))


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return tmp_path_factory.mktemp("artefacts")


@pytest.fixture(scope="module")
def reference(dist, out):
    return run("fmpy", dist, out, system.PHI_REF_DEG, STOP, STEP)


@pytest.fixture(scope="module")
def ssp_path(dist, out):
    return ssp.write_ssp(str(out / "sma_loop.ssp"), dist)


@pytest.fixture(scope="module")
def ssp_run(ssp_path):
    return ssp.simulate(ssp_path, STOP, STEP)


@pytest.fixture(scope="module")
def container_path(dist, out):
    return container.build(dist, str(out / "container"))


@pytest.fixture(scope="module")
def container_run(container_path):
    return container.simulate(container_path, STOP, STEP)


def flat_start_values():
    return {f"{c}.{v}": value for c, values in system.start_values().items()
            for v, value in values.items()}


def kp_phi0(dist):
    """Kp times the start angle, degC: the PID's response to seeing phi = 0 instead of phi0."""
    return bounds.parameter(dist, "pid", "Kp") * math.radians(system.START_ANGLE_DEG)


# --- SSP ---------------------------------------------------------------------------------

def test_the_ssp_holds_the_ssd_and_the_three_fmus(ssp_path):
    with zipfile.ZipFile(ssp_path) as z:
        names = sorted(z.namelist())
    assert names == sorted(["SystemStructure.ssd"] +
                           [f"resources/{f}" for f in system.FMU_FILES.values()])


def test_the_ssd_validates_against_the_ssp_1_0_schema(ssp_path):
    assert ssp.validation_errors(ssp.read_ssd_bytes(ssp_path)) == []
    fmpy_ssd.read_ssd(ssp_path, validate=True)  # fmpy's own check raises on an invalid .ssd


def test_the_schema_check_rejects_broken_documents(ssp_path):
    root = etree.fromstring(ssp.read_ssd_bytes(ssp_path))
    del root.attrib["version"]
    assert any("version" in e for e in ssp.validation_errors(etree.tostring(root)))
    root = etree.fromstring(ssp.read_ssd_bytes(ssp_path))
    real = root.find(".//ssv:Parameter/ssv:Real", ssp.NS)
    real.set("value", "ten")
    errors = ssp.validation_errors(etree.tostring(root))
    assert errors and all(e.startswith(ssp.SSV_SCHEMA) for e in errors), errors


def test_the_bindings_hold_the_system_start_values(ssp_path):
    bound = ssp.bound_parameters(ssp_path)
    assert bound == flat_start_values()
    assert bound["thermal.driver"] is True


def test_simulate_ssp_alone_ignores_the_bindings(ssp_path):
    # Without parameter_set fmpy runs the FMUs' defaults: the finger starts at its default
    # phi0 = 20 deg and the thermal FMU, out of driver mode, never heats.
    raw = simulate_ssp(ssp_path, stop_time=0.05, step_size=STEP)
    assert abs(raw["finger.phi"][0] - 20.0) < 0.5, "default phi0 = 20 deg, not the system's 32"
    assert np.all(raw["thermal.i_wire"] == 0.0)


def test_simulate_ssp_first_step_runs_on_zero_connectors(ssp_run, reference, dist):
    # thermal.T_cmd = 0: no current, the wire stays at ambient, where the reference heats it
    assert ssp_run["thermal.i_wire"][0] == 0.0 < reference["thermal.i_wire"][1]
    assert ssp_run["thermal.T_wire"][0] == system.AMBIENT_DEGC
    tau_d = bounds.parameter(dist, "thermal", "tau_drive")
    heated = (reference["pid.T_cmd"][0] - system.AMBIENT_DEGC) * -math.expm1(-STEP / tau_d)
    assert reference["thermal.T_wire"][1] - system.AMBIENT_DEGC == pytest.approx(heated, rel=1e-6)
    # pid.phi = 0 at the first sample: the command is Kp*phi0 lower for that sample period
    assert ssp_run["pid.T_cmd"][0] - reference["pid.T_cmd"][1] == pytest.approx(-kp_phi0(dist), rel=1e-9)


def test_simulate_ssp_matches_fmpy_within_the_startup_bound(ssp_run, reference, dist):
    assert len(ssp_run) == N_STEPS and ssp_run["time"][-1] == pytest.approx(STOP)
    bound = bounds.ssp_bound(reference, dist, N_STEPS, STEP)
    diff = max_difference(ssp_run, reference)
    assert bound < 0.5, f"bound {bound:.3f} deg"
    assert diff <= bound, f"max |phi_ssp - phi_fmpy| = {diff:.3f} deg > bound {bound:.3f} deg"
    assert abs(ssp_run["finger.phi"][-1] - system.PHI_REF_DEG) <= 0.3


def test_libcosim_applies_the_same_ssp_bindings(ssp_path, reference):
    # an independent SSP importer reads the ParameterBindings and runs the loop as libcosim_master
    final = ssp.final_values_libcosim(ssp_path, STOP, STEP)
    limit = bounds.libcosim_bound(reference, N_STEPS, STEP)
    assert abs(final["finger.phi"] - reference["finger.phi"][-1]) <= limit
    for col in system.RECORD_COLUMNS:
        assert final[col] == pytest.approx(reference[col][-1], rel=1e-9, abs=1e-12), col


# --- container ---------------------------------------------------------------------------

def test_the_container_passes_fmpy_validate(container_path):
    assert validate_fmu(container_path) == []


def test_the_container_passes_fmutool_check(container_path):
    proc = subprocess.run([sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmutool",
                           "-input", container_path, "-check"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_container_interface(container_path):
    variables = container.variables(container_path)
    assert variables["phi_ref"] == ("input", repr(system.PHI_REF_DEG))
    outputs = {name for name, (causality, _) in variables.items() if causality == "output"}
    assert outputs == set(container.output_names())
    assert {"phi", "T_wire", "T_cmd"} <= outputs


def test_the_container_steps_with_the_system_step(container_path):
    lines = [line for line in container.container_txt(container_path).splitlines()
             if not line.startswith("#")]
    flags, internal_step = lines[0].split(), float(lines[1])
    assert flags == ["0", "0", "0"], "parallel (Jacobi), mono-thread, no profiling"
    assert internal_step == STEP


def test_the_container_is_bit_identical_to_fmpy_master(container_run, reference):
    assert np.array_equal(container_run["time"], reference["time"])
    for col in system.RECORD_COLUMNS:
        assert np.array_equal(container_run[col], reference[col]), col


def test_a_loop_cut_at_the_pid_initializes_it_with_phi_zero(dist, out, reference):
    path = container.build(dist, str(out / "cut_at_pid"), order=("pid", "thermal", "finger"))
    r = container.simulate(path, stop_time=0.05, step_size=STEP)
    assert r["pid.T_cmd"][0] - reference["pid.T_cmd"][0] == pytest.approx(-kp_phi0(dist), rel=1e-9)
    assert r["finger.phi"][0] == reference["finger.phi"][0], "the finger is not affected"
