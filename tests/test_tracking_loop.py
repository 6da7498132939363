"""Issue #9 through fmpy: SmaPid's tracking strategy (the default) drives SmaFinger.

Setting of every target: Gauss-Seidel (the PID reads phi and steps, the finger reads T_cmd and
steps), 1 ms, start at rest at 32 deg with the wire at 23 degC (phi0 32, T_phi0 23, T_wire0 23
on both FMUs), finger delay 0.4 s, controller at its defaults.
"""

import numpy as np
import pytest

from cosim.closed_loop import (STAIRCASE_DEG, STAIR_SECONDS, STEPS_DEG, TABLE2_KINETICS, overshoot,
                               settling_time, staircase_levels, staircase_run, tracking_loop, window)
from cosim.tracking_spread import SAMPLE_SEED, passes, random_plants
from cosim.tracking_thermal import thermal_step

STOP = 20.0


@pytest.fixture(scope="module")
def steps(dist):
    return {ref: tracking_loop(str(dist), ref, STOP) for ref in STEPS_DEG}


@pytest.mark.parametrize("ref", STEPS_DEG)
def test_step_is_within_half_a_degree_from_one_second(steps, ref):
    r = steps[ref]
    assert r["finger.phi"][0] == pytest.approx(32.0, abs=1e-9)
    late = window(r, 1.0, STOP)
    worst = float(np.max(np.abs(late["finger.phi"] - ref)))
    assert worst <= 0.5, f"|phi - ref| reaches {worst:.3f} deg after 1 s"


@pytest.mark.parametrize("ref", STEPS_DEG)
def test_step_ends_within_five_hundredths(steps, ref):
    end = steps[ref]["finger.phi"][-1]
    assert abs(end - ref) <= 0.05, f"phi(20 s) = {end:.4f}"


@pytest.mark.parametrize("ref", STEPS_DEG)
def test_step_overshoot_is_at_most_half_a_degree(steps, ref):
    assert overshoot(steps[ref], ref) <= 0.5


def test_nothing_moves_before_the_delay(steps):
    for r in steps.values():
        before = r["time"] < 0.4 - 1e-9
        assert np.all(np.abs(r["finger.phi"][before] - 32.0) < 0.05)


@pytest.fixture(scope="module")
def stairs(dist):
    return staircase_run(str(dist))


def test_staircase_levels_are_reached_in_time_and_held(stairs):
    rows = staircase_levels(stairs)
    assert [r[0] for r in rows] == list(STAIRCASE_DEG)
    for level, ts, err, _ in rows:
        assert ts is not None and ts <= 1.5, f"{level} deg: within 0.5 deg only from {ts} s"
        assert abs(err) <= 0.1, f"{level} deg: ends {err:+.3f} deg off"
    assert stairs["time"][-1] == pytest.approx(STAIR_SECONDS * len(STAIRCASE_DEG))


@pytest.mark.parametrize("ref", [10.0, 20.0])
def test_table2_kinetics_plant_settles_within_four_seconds(dist, ref):
    r = tracking_loop(str(dist), ref, STOP, finger_start=TABLE2_KINETICS)
    ts = settling_time(r, ref)
    assert ts is not None and ts <= 4.0, f"settled (0.5 deg) at {ts}"
    assert abs(r["finger.phi"][-1] - ref) <= 0.1, f"ends at {r['finger.phi'][-1]:.3f}"


@pytest.mark.parametrize("index", range(10))
def test_seeded_random_plants(dist, index):
    # The first ten of the seeded 100-plant spread (tests/cosim/tracking_spread.py runs all 100).
    plant = random_plants(100, SAMPLE_SEED)[index]
    for ref in (10.0, 20.0):
        r = tracking_loop(str(dist), ref, STOP, finger_start=plant)
        ok, why = passes(r, ref)
        assert ok, f"plant {index} {plant}: {ref} deg {why}"


def test_one_and_ten_millisecond_steps_agree(dist):
    fine = tracking_loop(str(dist), 10.0, STOP, 1e-3)
    coarse = tracking_loop(str(dist), 10.0, STOP, 1e-2)
    on_coarse_grid = np.interp(coarse["time"], fine["time"], fine["finger.phi"])
    assert np.max(np.abs(on_coarse_grid - coarse["finger.phi"])) <= 0.1


@pytest.mark.parametrize("ref", STEPS_DEG)
def test_with_the_wire_heat_model_every_step_is_reached(dist, ref):
    r = thermal_step(str(dist), ref)
    end = r["finger.phi"][-1]
    assert abs(end - ref) <= 0.1, f"phi(20 s) = {end:.3f}"
    assert settling_time(r, ref) is not None
