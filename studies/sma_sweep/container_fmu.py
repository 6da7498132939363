"""Builds a study's system as one fmu-manipulation-toolbox container FMU, on the client.

The description follows tests/cosim/container.py (its docstring gives the reasons):
- the finger is the first embedded FMU: the container cuts the loop before the first FMU at
  initialization, and the finger's initial outputs come from its parameters only;
- one LINK per connection, auto-link/input/output off, so the container holds exactly the
  system's wiring;
- START for every fixed start value: the container sets them in its SetupExperiment;
- INPUT for every varied parameter (and pid.phi_ref when it is scheduled), exposed as
  "<component>.<variable>", set by loop_container per run;
- OUTPUT finger.phi as "phi" and pid.T_cmd as "T_cmd".
The container's internal step is the study's communication step.
"""

import csv
import io
import os
import subprocess
import sys
import tempfile

from fmpy import read_model_description

from .systems import REFERENCE

NAME = "SmaLoop"
OUTPUTS = (("finger", "phi", "phi"), ("pid", "T_cmd", "T_cmd"))


def _format(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def _order(study):
    if study.scheme == "gauss_seidel":
        # sequential mode steps the FMUs in this order: the system's (PID first)
        return list(study.system.fmus)
    return ["finger"] + [c for c in study.system.fmus if c != "finger"]


def exposed(study):
    """(component, variable) of the container inputs, in the study's order."""
    names = [(p.component, p.variable) for p in study.varied]
    if study.schedule is not None and REFERENCE not in names:
        names.append(REFERENCE)
    return names


def rows(study):
    varied = {(p.component, p.variable) for p in study.varied}
    out = [["FMU", f"{c}.fmu", "", "", ""] for c in _order(study)]
    out += [["LINK", f"{c.src}.fmu", c.src_var, f"{c.dst}.fmu", c.dst_var] for c in study.system.connections]
    for component, values in study.starts.items():
        out += [["START", f"{component}.fmu", var, _format(value), ""]
                for var, value in values.items() if (component, var) not in varied]
    out += [["INPUT", "", f"{c}.{v}", f"{c}.fmu", v] for c, v in exposed(study)]
    out += [["OUTPUT", f"{c}.fmu", v, "", name] for c, v, name in OUTPUTS]
    return out


def _unwired(study):
    linked = {(c.dst, c.dst_var) for c in study.system.connections} | set(exposed(study))
    out = []
    for component, path in study.fmu_paths.items():
        for v in read_model_description(path).modelVariables:
            if v.causality == "input" and (component, v.name) not in linked:
                out.append((component, v.name))
    return out


def build(study):
    """The container FMU's bytes; raises RuntimeError with the builder's errors."""
    with tempfile.TemporaryDirectory(prefix="sma-sweep-container-") as tmp:
        for component, path in study.fmu_paths.items():
            with open(path, "rb") as src, open(os.path.join(tmp, f"{component}.fmu"), "wb") as dst:
                dst.write(src.read())
        text = io.StringIO()
        writer = csv.writer(text, delimiter=";", lineterminator="\n")
        writer.writerow(["rule", "from_fmu", "from_port", "to_fmu", "to_port"])
        writer.writerows(rows(study))
        with open(os.path.join(tmp, f"{NAME}.csv"), "w") as f:
            f.write(text.getvalue())
        proc = subprocess.run(
            [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer",
             "-container", f"{NAME}.csv:{study.step!r}", "-fmu-directory", tmp,
             "-no-auto-link", "-no-auto-input", "-no-auto-output"]
            + (["-sequential"] if study.scheme == "gauss_seidel" else []),
            capture_output=True, text=True)
        log = proc.stdout + proc.stderr
        allowed = [f"{c}.fmu/{v}' is not connected" for c, v in _unwired(study)]
        errors = [line for line in log.splitlines()
                  if ("ERROR" in line or "CRITICAL" in line) and not any(a in line for a in allowed)]
        path = os.path.join(tmp, f"{NAME}.fmu")
        if proc.returncode != 0 or errors or not os.path.isfile(path):
            raise RuntimeError(f"fmucontainer failed (exit {proc.returncode}):\n"
                               + "\n".join(errors or [log[-4000:]]))
        with open(path, "rb") as f:
            return f.read()
