"""What a worker needs to run samples: plain, picklable data (no ctypes, no paths of the
client's disk). The FMU files themselves travel separately, in the FmuBundle plugin."""

from dataclasses import dataclass

from .systems import REFERENCE


@dataclass(frozen=True)
class RunSpec:
    engine: str  # "container" or "fmpy"
    scheme: str  # "jacobi" or "gauss_seidel" (components step in `components` order)
    bundle: str  # key of the FmuBundle holding the FMUs
    components: tuple  # component names, stepping order
    fmu_files: tuple  # (component, FMU file name in the bundle) for fmpy; (("container", name),)
    connections: tuple  # (src, src_var, dst, dst_var)
    fixed: tuple  # (component, variable, FMI type, value): start values of every run
    varied: tuple  # (component, variable, FMI type): set from each sample's values
    schedule: tuple  # (step index, phi_ref deg), ascending; () for none
    target: float | None  # reference at the end when pid.phi_ref is not varied/scheduled
    step: float
    n_steps: int
    stop_time: float
    record_every: int  # trajectory kept every this many steps
    band: float
    max_settling_time: float | None
    max_overshoot: float | None
    container_vrs: tuple = ()  # container variable name -> (vr, type) pairs, container engine

    def final_target(self, values):
        """(reference at the end, step index where it was set) of a sample."""
        if self.schedule:
            step, value = self.schedule[-1]
            return value, step
        name = f"{REFERENCE[0]}.{REFERENCE[1]}"
        if name in values:
            return float(values[name]), 0
        return self.target, 0


def make(study, engine, bundle, container_vrs=()):
    fixed = []
    varied_names = {(p.component, p.variable) for p in study.varied}
    for component, values in study.starts.items():
        for var, value in values.items():
            if (component, var) not in varied_names:
                fixed.append((component, var, study.types[(component, var)], value))
    target = None
    pid_starts = study.starts.get(REFERENCE[0], {})
    if REFERENCE[1] in pid_starts:
        target = float(pid_starts[REFERENCE[1]])
    else:
        from .study import _variables

        target = float(_variables(study.fmu_paths[REFERENCE[0]])[REFERENCE[1]].start)
    schedule = tuple((int(round(t / study.step)), v) for t, v in (study.schedule or ()))
    if engine == "container":
        fmu_files = (("container", "container.fmu"),)
    else:
        fmu_files = tuple((c, f"{c}.fmu") for c in study.system.fmus)
    return RunSpec(
        engine=engine, scheme=study.scheme, bundle=bundle, components=tuple(study.system.fmus), fmu_files=fmu_files,
        connections=tuple((c.src, c.src_var, c.dst, c.dst_var) for c in study.system.connections),
        fixed=tuple(fixed),
        varied=tuple((p.component, p.variable, p.type) for p in study.varied),
        schedule=schedule, target=target, step=study.step, n_steps=study.n_steps,
        stop_time=study.stop_time, record_every=int(round(study.record_interval / study.step)),
        band=study.settling_band, max_settling_time=study.max_settling_time,
        max_overshoot=study.max_overshoot, container_vrs=tuple(container_vrs))
