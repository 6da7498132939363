"""The paper's closed loop (Fig. 7): SmaPid drives SmaFinger's wire temperature.

Run as a script to reproduce Figs. 8-11: step responses from 32 deg to 5, 10, 15 and 20 deg,
written as CSV and PNG, with a table of final angle and settling time.
"""

import argparse
import os
import sys

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim.fmpy_master import Component, Connection, simulate
else:
    from .fmpy_master import Component, Connection, simulate

REFERENCES_DEG = (5.0, 10.0, 15.0, 20.0)
START_ANGLE_DEG = 32.0
# The closed loop starts at rest with the wire at ambient temperature.
AMBIENT_DEGC = 23.0
SETTLING_BAND_DEG = 0.5

RECORD = [
    ("finger", "phi"),
    ("finger", "xi"),
    ("finger", "T_wire_delayed"),
    ("pid", "T_cmd"),
]


def closed_loop(dist, phi_ref, stop_time=20.0, step_size=1e-3, pid_start=None, finger_start=None):
    """Simulates one step response; returns the recorded structured array."""
    finger_values = {"phi0": START_ANGLE_DEG, "T_phi0": AMBIENT_DEGC, "T_wire0": AMBIENT_DEGC}
    finger_values.update(finger_start or {})
    pid_values = {"phi_ref": phi_ref}
    pid_values.update(pid_start or {})
    components = [
        Component("pid", os.path.join(dist, "SmaPid.fmu"), pid_values),
        Component("finger", os.path.join(dist, "SmaFinger.fmu"), finger_values),
    ]
    connections = [
        Connection("pid", "T_cmd", "finger", "T_wire"),
        Connection("finger", "phi", "pid", "phi"),
    ]
    return simulate(components, connections, stop_time, step_size, RECORD)


def settling_time(result, phi_ref, band=SETTLING_BAND_DEG):
    """Time from which the angle stays within `band` of the reference; None if it never does."""
    outside = np.abs(result["finger.phi"] - phi_ref) > band
    if outside[-1]:
        return None
    last_outside = np.nonzero(outside)[0]
    return 0.0 if last_outside.size == 0 else float(result["time"][last_outside[-1] + 1])


def overshoot(result, phi_ref):
    """How far, deg, the angle went past the reference in the direction of travel."""
    phi = result["finger.phi"]
    start = phi[0]
    if phi_ref < start:
        return max(0.0, float(phi_ref - phi.min()))
    return max(0.0, float(phi.max() - phi_ref))


def write_csv(path, result):
    header = ",".join(result.dtype.names)
    np.savetxt(path, result.view((float, len(result.dtype.names))), delimiter=",",
               header=header, comments="", fmt="%.9g")


def plot(path, results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_phi, ax_t) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for phi_ref, result in results.items():
        line, = ax_phi.plot(result["time"], result["finger.phi"], label=f"ref {phi_ref:g}°")
        ax_phi.axhline(phi_ref, color=line.get_color(), linestyle=":", linewidth=0.8)
        ax_t.plot(result["time"], result["pid.T_cmd"], color=line.get_color(), label=f"T_cmd, ref {phi_ref:g}°")
        ax_t.plot(result["time"], result["finger.T_wire_delayed"], color=line.get_color(),
                  linestyle="--", linewidth=0.8)
    ax_phi.set_ylabel("angle below horizontal φ (deg)")
    ax_phi.invert_yaxis()
    ax_phi.legend(loc="center right")
    ax_phi.set_title("SmaPid + SmaFinger, 0.4 s input delay (paper Figs. 8-11)")
    ax_t.set_ylabel("wire temperature (°C)\nsolid: command, dashed: delayed")
    ax_t.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_all(dist, out_dir, stop_time=20.0, step_size=1e-3):
    os.makedirs(out_dir, exist_ok=True)
    results = {}
    for phi_ref in REFERENCES_DEG:
        result = closed_loop(dist, phi_ref, stop_time, step_size)
        write_csv(os.path.join(out_dir, f"closed_loop_{phi_ref:g}deg.csv"), result)
        results[phi_ref] = result
    plot(os.path.join(out_dir, "closed_loop.png"), results)
    return results


def table(results):
    lines = ["reference  final angle  settling (±0.5°)  overshoot",
             "    (deg)        (deg)               (s)      (deg)"]
    for phi_ref, result in results.items():
        ts = settling_time(result, phi_ref)
        settled = f"{ts:17.2f}" if ts is not None else "      not settled"
        lines.append(f"{phi_ref:9g}  {result['finger.phi'][-1]:11.3f}  {settled}  {overshoot(result, phi_ref):9.3f}")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--dist", default="dist", help="folder with SmaPid.fmu and SmaFinger.fmu")
    parser.add_argument("--out", default=os.path.join("out", "closed_loop"), help="folder for CSV and PNG")
    parser.add_argument("--stop-time", type=float, default=20.0)
    parser.add_argument("--step", type=float, default=1e-3, help="communication step, s")
    args = parser.parse_args()
    results = run_all(args.dist, args.out, args.stop_time, args.step)
    print(table(results))
    print(f"wrote {args.out}/closed_loop.png and one CSV per reference")


if __name__ == "__main__":
    main()
