"""The three-FMU loop as one FMU: an fmu-manipulation-toolbox 2.0 container.

`build` writes the container's CSV description from cosim/system.py and runs `fmucontainer`:
- `FMU;<component>.fmu`: each FMU is copied under its component name, so the embedded FMUs
  are named like the components of the scripted masters;
- `LINK` per system connection; auto-link, auto-input and auto-output are off
  (`-no-auto-link -no-auto-input -no-auto-output`), so the container holds exactly this wiring
  (auto-link would also find all three links, since the port names match, but by accident);
- `START` per start value (Booleans as true/false); the container sets them on its embedded
  FMUs in its SetupExperiment, before their initialization;
- `INPUT` for each unconnected input that has a start value (pid.phi_ref), exposed under its
  variable name ("phi_ref") with that start; `OUTPUT` for each recorded variable, exposed
  under its variable name ("phi", "T_wire", "T_cmd", ...). Not "<component>.<variable>":
  the builder already names the local variable of each link "<embedded FMU stem>.<port>"
  ("finger.phi"), and it does not check an OUTPUT name against those, so the container would
  declare "finger.phi" twice and fail `fmpy validate` (observed). `simulate` renames the
  columns to "<component>.<variable>", the result columns of every other runner.
The one input left out, thermal.current, is unused in driver mode; the builder reports it as
"not connected", which `build` accepts for exactly that input and no other error.

How the container steps (read in the upstream runtime source, container/container.c, of a
version close to the installed 2.0 runtime; every point that matters here is checked by
tests/test_ssp_container.py on the installed one):
- The internal step is the `:<step>` of `-container sys.csv:<step>`, here the system's h.
  An outer doStep(t, H) makes int((t + H - t_c + tol)/h) internal steps, t_c = nb_steps*h.
- Each internal step (default "parallel, mono-thread" mode) sets every embedded FMU's linked
  inputs from the container's buffers, steps every FMU from t_c = nb_steps*h by h, then reads
  every FMU's outputs into the buffers: Jacobi with a one-step delay, the scheme of
  fmpy_master, with the same t (nb_steps*h is k*h as a double) and the same constant h.
- Container outputs are read from the embedded FMU itself (values after the last step), and
  container inputs are forwarded to the embedded FMU at once.
- Initialization: the links are propagated once, FMU by FMU, in a topological order. The
  loop is cut before the first FMU of the configuration (the builder warns about it), and
  that FMU's loop input is set from the link's buffer, which still holds 0.0 (observed: with
  the PID first it initializes with phi = 0, and T_cmd(0) is Kp*32 deg lower).
  fmpy_master instead makes one routing pass per FMU. `build` therefore lists the finger
  first: its initial outputs come from its parameters (phi0, T_phi0, T_wire0), not from its
  input T_wire, so the cut changes nothing. After initialization every input is set from a
  buffer before every step, so the cut matters at t = 0 only.
So with outer step = internal step = h, the container runs the same (t, h) sequence on the
same inputs as fmpy_master.
"""

import argparse
import csv
import io
import os
import shutil
import subprocess
import sys
import zipfile
import xml.etree.ElementTree as ET

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim import system
else:
    from . import system

from fmpy import read_model_description, simulate_fmu

CONTAINER_NAME = "SmaLoop"
HEADER = ["rule", "from_fmu", "from_port", "to_fmu", "to_port"]
# The container initializes its loop from the first FMU of this order on (module docstring).
CONFIGURATION_ORDER = ("finger", "pid", "thermal")


def embedded_name(component):
    return f"{component}.fmu"


def _format(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def _inputs(dist):
    """Component name -> names of its FMU inputs."""
    return {name: [v.name for v in read_model_description(system.fmu_path(dist, name)).modelVariables
                   if v.causality == "input"]
            for name in system.FMU_FILES}


def exposed_inputs(dist, phi_ref=system.PHI_REF_DEG):
    """(component, variable) of the unconnected inputs with a start value: container inputs."""
    connected = {(c.dst, c.dst_var) for c in system.CONNECTIONS}
    values = system.start_values(phi_ref)
    return [(name, var) for name, names in _inputs(dist).items() for var in names
            if (name, var) not in connected and var in values[name]]


def unwired_inputs(dist, phi_ref=system.PHI_REF_DEG):
    """(component, variable) of the inputs neither linked nor exposed."""
    connected = {(c.dst, c.dst_var) for c in system.CONNECTIONS}
    exposed = set(exposed_inputs(dist, phi_ref))
    return [(name, var) for name, names in _inputs(dist).items() for var in names
            if (name, var) not in connected | exposed]


def description_rows(dist, phi_ref=system.PHI_REF_DEG, order=CONFIGURATION_ORDER):
    """The CSV rules of the container, from cosim/system.py; `order` is the FMU order."""
    if sorted(order) != sorted(system.FMU_FILES):
        raise ValueError("the configuration order must list every component once")
    rows = [["FMU", embedded_name(name), "", "", ""] for name in order]
    rows += [["LINK", embedded_name(c.src), c.src_var, embedded_name(c.dst), c.dst_var]
             for c in system.CONNECTIONS]
    for name, values in system.start_values(phi_ref).items():
        rows += [["START", embedded_name(name), var, _format(value), ""]
                 for var, value in values.items()]
    rows += [["INPUT", "", var, embedded_name(name), var]
             for name, var in exposed_inputs(dist, phi_ref)]
    rows += [["OUTPUT", embedded_name(name), var, "", var] for name, var in system.RECORD]
    return rows


def output_names():
    """Container output name -> result column; the recorded variable names must be unique."""
    names = {var: system.column(name, var) for name, var in system.RECORD}
    if len(names) != len(system.RECORD):
        raise ValueError("two recorded variables share a name: the container outputs would clash")
    return names


def description_csv(dist, phi_ref=system.PHI_REF_DEG, order=CONFIGURATION_ORDER):
    text = io.StringIO()
    writer = csv.writer(text, delimiter=";", lineterminator="\n")
    writer.writerow(HEADER)
    writer.writerows(description_rows(dist, phi_ref, order))
    return text.getvalue()


def _copy_fmus(dist, build_dir):
    for name in system.FMU_FILES:
        shutil.copyfile(system.fmu_path(dist, name), os.path.join(build_dir, embedded_name(name)))


def _unexpected_errors(log, allowed_inputs):
    """ERROR/CRITICAL lines of the builder's log, except "Input '<fmu>/<port>' is not
    connected" for the inputs in `allowed_inputs`."""
    allowed = {f"{embedded_name(c)}/{v}' is not connected" for c, v in allowed_inputs}
    lines = [line for line in log.splitlines() if "ERROR" in line or "CRITICAL" in line]
    return [line for line in lines if not any(a in line for a in allowed)]


def build(dist, build_dir, phi_ref=system.PHI_REF_DEG, step_size=system.STEP_SIZE,
          order=CONFIGURATION_ORDER):
    """Builds <build_dir>/SmaLoop.fmu; returns its path. Raises on any builder error."""
    os.makedirs(build_dir, exist_ok=True)
    _copy_fmus(dist, build_dir)
    description = os.path.join(build_dir, f"{CONTAINER_NAME}.csv")
    with open(description, "w") as f:
        f.write(description_csv(dist, phi_ref, order))
    proc = subprocess.run(
        [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer",
         "-container", f"{CONTAINER_NAME}.csv:{step_size!r}", "-fmu-directory", build_dir,
         "-no-auto-link", "-no-auto-input", "-no-auto-output"],
        capture_output=True, text=True)
    log = proc.stdout + proc.stderr
    errors = _unexpected_errors(log, unwired_inputs(dist, phi_ref))
    path = os.path.join(build_dir, f"{CONTAINER_NAME}.fmu")
    if proc.returncode != 0 or errors or not os.path.isfile(path):
        raise RuntimeError(f"fmucontainer failed (exit {proc.returncode}):\n" + "\n".join(errors or [log[-4000:]]))
    return path


def container_txt(path):
    """resources/container.txt of a built container: what its runtime reads."""
    with zipfile.ZipFile(path) as z:
        return z.read("resources/container.txt").decode()


def variables(path):
    """Container variable name -> (causality, start or None), from its modelDescription.xml."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    result = {}
    for v in root.find("ModelVariables"):
        start = v[0].get("start") if len(v) else None
        result[v.get("name")] = (v.get("causality"), start)
    return result


def simulate(path, stop_time=system.STOP_TIME, step_size=system.STEP_SIZE):
    """Runs the container with fmpy's simulate_fmu, communication step = internal step;
    returns a structured array with `time` and the recorded columns, one row per step."""
    names = output_names()
    result = simulate_fmu(path, stop_time=stop_time, output_interval=step_size,
                          output=list(names))
    dtype = [("time", float)] + [(col, float) for col in names.values()]
    out = np.empty(len(result), dtype=dtype)
    out["time"] = result["time"]
    for name, col in names.items():
        out[col] = result[name]
    return out


def main():
    parser = argparse.ArgumentParser(description="Builds the three-FMU loop as an "
                                     "fmu-manipulation-toolbox container and runs it with fmpy.")
    system.add_run_arguments(parser, os.path.join("out", "three_fmu_loop", "container"))
    args = parser.parse_args()
    path = build(args.dist, args.out, args.phi_ref, args.step)
    result = simulate(path, args.stop_time, args.step)
    print(f"wrote {path}")
    print(f"container: phi({result['time'][-1]:g} s) = {result['finger.phi'][-1]:.4f} deg")


if __name__ == "__main__":
    main()
