"""The tracking strategy on seeded random plants (issue #9): SmaFinger's A_s, A_f, M_s, M_f
each moved by up to ±2 °C, E_A and E_M by up to ±10 %, delay 0.3-0.5 s; SmaPid keeps its
defaults (the calibrated internal model, delay 0.4 s). A plant passes when both 10° and 20°
are within ±0.5° from 4 s on and end within 0.1° at 20 s.

    python tests/cosim/tracking_spread.py [--dist dist] [--n 100] [--seed 2026]

prints the pass rate and every failing plant (tests/test_tracking_loop.py runs the first ten).
"""

import argparse
import os
import sys

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim.closed_loop import settling_time, tracking_loop
else:
    from .closed_loop import settling_time, tracking_loop

SAMPLE_SEED = 2026
# SmaFinger's calibrated defaults, the centre of the spread.
CENTRE = {"A_s": 65.5, "A_f": 90.5, "M_s": 50.0, "M_f": 25.0, "E_A": 69e9, "E_M": 30e9}
REFERENCES = (10.0, 20.0)
SETTLE_LIMIT_S = 4.0
END_TOLERANCE_DEG = 0.1


def random_plants(n, seed=SAMPLE_SEED):
    """n dicts of SmaFinger start values, drawn with numpy's default generator."""
    rng = np.random.default_rng(seed)
    plants = []
    for _ in range(n):
        p = {name: CENTRE[name] + rng.uniform(-2.0, 2.0) for name in ("A_s", "A_f", "M_s", "M_f")}
        p["E_A"] = CENTRE["E_A"] * (1.0 + rng.uniform(-0.1, 0.1))
        p["E_M"] = CENTRE["E_M"] * (1.0 + rng.uniform(-0.1, 0.1))
        p["delay"] = rng.uniform(0.3, 0.5)
        plants.append(p)
    return plants


def passes(result, phi_ref):
    """(ok, what failed) for one run against the spread's criteria."""
    ts = settling_time(result, phi_ref)
    end = float(result["finger.phi"][-1])
    if ts is None or ts > SETTLE_LIMIT_S:
        return False, f"settles (±0.5°) at {ts} s"
    if abs(end - phi_ref) > END_TOLERANCE_DEG:
        return False, f"ends at {end:.3f}°"
    return True, f"settles at {ts:.2f} s, ends at {end:.3f}°"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dist", default="dist")
    parser.add_argument("--n", type=int, default=100)
    parser.add_argument("--seed", type=int, default=SAMPLE_SEED)
    args = parser.parse_args()
    ok = 0
    settles = {r: [] for r in REFERENCES}
    for i, plant in enumerate(random_plants(args.n, args.seed)):
        good = True
        notes = []
        for ref in REFERENCES:
            result = tracking_loop(args.dist, ref, 20.0, finger_start=plant)
            passed, why = passes(result, ref)
            ts = settling_time(result, ref)
            if ts is not None:
                settles[ref].append(ts)
            good &= passed
            notes.append(f"{ref:g}°: {why}")
        ok += good
        if not good:
            shown = ", ".join(f"{k} {v:.4g}" for k, v in plant.items())
            print(f"plant {i} fails ({shown}): " + "; ".join(notes), flush=True)
    print(f"{ok}/{args.n} plants pass (10° and 20° within ±0.5° from ≤ {SETTLE_LIMIT_S:g} s and "
          f"within {END_TOLERANCE_DEG:g}° at 20 s), seed {args.seed}")
    for ref in REFERENCES:
        s = np.array(settles[ref])
        print(f"  {ref:g}°: settling (±0.5°) median {np.median(s):.2f} s, 95th percentile "
              f"{np.percentile(s, 95):.2f} s, max {s.max():.2f} s over {s.size} settled runs")


if __name__ == "__main__":
    main()
