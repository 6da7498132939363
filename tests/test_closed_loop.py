"""The paper's closed loop (Figs. 8-11) through fmpy: SmaPid with strategy `paper` drives
SmaFinger with the 0.4 s input delay, from 32 deg, with the default (tuned) gains, on the
Jacobi master the figures were measured with."""

import numpy as np
import pytest

from cosim.closed_loop import closed_loop, overshoot

STOP = 20.0


@pytest.fixture(scope="module")
def responses(dist):
    return {ref: closed_loop(str(dist), ref, STOP, 1e-3, strategy="paper") for ref in (5.0, 10.0, 15.0, 20.0)}


@pytest.mark.parametrize("ref", [5.0, 10.0, 15.0])
def test_reference_reached_without_overshoot(responses, ref):
    r = responses[ref]
    assert r["finger.phi"][0] == pytest.approx(32.0, abs=1e-9), "the loop starts at 32 deg"
    assert abs(r["finger.phi"][-1] - ref) <= 0.3, f"final angle {r['finger.phi'][-1]:.3f}"
    # The README's closed-loop table prints the overshoot to two decimals as 0.00.
    assert overshoot(r, ref) < 0.005


@pytest.mark.parametrize("ref", [5.0, 10.0, 15.0])
def test_nothing_moves_before_the_input_delay(responses, ref):
    r = responses[ref]
    before = r["time"] < 0.4 - 1e-9
    assert np.all(np.abs(r["finger.phi"][before] - 32.0) < 0.05)


def test_twenty_degrees_fails_as_in_the_paper(responses):
    # Fig. 11: the controller cannot lift the finger to 20 deg within the run. The
    # feed-forward asks for the cold end of the map (33 degC, below A_s), so only the
    # integrator can add heat; docs/model.md explains the mechanism.
    r = responses[20.0]
    assert r["finger.phi"][-1] > 25.0


def test_communication_step_does_not_change_the_response(dist):
    fine = closed_loop(str(dist), 10.0, STOP, 1e-3, strategy="paper")
    coarse = closed_loop(str(dist), 10.0, STOP, 1e-2, strategy="paper")
    on_coarse_grid = np.interp(coarse["time"], fine["time"], fine["finger.phi"])
    assert np.max(np.abs(on_coarse_grid - coarse["finger.phi"])) <= 0.1
