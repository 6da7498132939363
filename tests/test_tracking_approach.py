"""SmaPid's `approach_margin` through fmpy (docs/model.md, "The tracking strategy").

A plant whose heating branch sits 2 degC colder than the controller's model (A_s and A_f
both lowered by 2 degC, inside issue #9's spread) lifts past 10 deg on the direct first move;
with the margin the first move stops short and the second, made on the learnt branch, lands
on the target. Setting as tests/test_tracking_loop.py (Gauss-Seidel, 1 ms, start at rest at
32 deg, finger delay 0.4 s).
"""

import pytest

from cosim.closed_loop import overshoot, settling_time, tracking_loop

REF = 10.0
COLD_BRANCH = {"A_s": 63.5, "A_f": 88.5}


@pytest.fixture(scope="module")
def runs(dist):
    return {m: tracking_loop(str(dist), REF, 10.0, finger_start=COLD_BRANCH,
                             pid_start={"approach_margin": m})
            for m in (0.0, 2.0)}


def test_the_direct_first_move_overshoots_this_plant(runs):
    assert overshoot(runs[0.0], REF) > 1.0


def test_the_margin_cuts_the_overshoot_below_the_studys_limit(runs):
    direct, careful = overshoot(runs[0.0], REF), overshoot(runs[2.0], REF)
    assert careful <= 1.0 and careful < direct - 1.0, f"{careful:.3f} against {direct:.3f} deg"


def test_with_the_margin_the_step_still_settles(runs):
    r = runs[2.0]
    ts = settling_time(r, REF)
    assert ts is not None and ts <= 4.0, f"settled (0.5 deg) at {ts}"
    assert abs(r["finger.phi"][-1] - REF) <= 0.1, f"ends at {r['finger.phi'][-1]:.3f}"
