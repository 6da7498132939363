"""The three-FMU loop as an SSP 1.0 package, and its run on fmpy's SSP master.

`write_ssp` generates SystemStructure.ssd from cosim/system.py and zips it with the three FMUs
as resources/<FMU file>. What the .ssd holds, and why:
- one Component per system component, its `source` "resources/<file>.fmu";
- Connectors only for connected variables and recorded outputs, typed `ssc:Real` from the
  FMU's modelDescription (SSP: the kind must match the FMI 2.0 causality). A connector on an
  unconnected *input* would be a trap: fmpy's master sets every input connector before every
  step, so an unconnected one would force that input to 0.0;
- one Connection per system connection;
- the start values as a ParameterBinding per component with an inline ssv:ParameterSet whose
  names are the FMU variable names (SSP 1.0 §ParameterBinding: "names ... must match the names
  of the FMU variables"; applied before EnterInitializationMode). libcosim's SSP reader takes
  component bindings only, so that is where they go. phi_ref is an FMU input, bound like the
  parameters: SSP allows "start values of other variables", and the PID accepts it before
  initialization, as it does from the scripted masters;
- a DefaultExperiment with the system's stop time.
`validation_errors` checks the .ssd against fmpy's SSP 1.0 XSD
(SystemStructureDescription.xsd), and each inline ParameterSet against
SystemStructureParameterValues.xsd, which the .ssd schema leaves unchecked
(`xs:any processContents="lax"` with the ssv namespace not imported).

fmpy.ssp.simulation.simulate_ssp (fmpy 0.3.32), read in its source:
- It parses ParameterBindings (`read_ssd` keeps them on each component) but never applies them:
  `instantiate_fmu` sets only the `parameter_set` argument of `simulate_ssp`, matching names
  "<component>.<variable>" (path below the root system). `parameter_set` below builds that
  argument from the bindings read back from the .ssp, so the run uses the file's configuration.
- It sets a Boolean as `value != 0.0`: the string "false" (as read from an .ssv) would become
  True. `parameter_set` converts each value to its Python type first (False != 0.0 is False).
- No stop time is passed to SetupExperiment, and no input is set during initialization: every
  FMU initializes from its own start values and the bound parameters.
- Every connector starts at 0.0, and in each step inputs are set from the connectors, all FMUs
  step (Jacobi), then outputs are copied along the connections. So in the first step every
  connected input is 0.0 instead of its source's initial output: pid.phi = 0 (not 32 deg),
  thermal.T_cmd = 0 degC (no current), finger.T_wire = 0 degC. From the second step on the
  scheme is the fmpy master's one-step-delay Jacobi.
- Time is accumulated, t += h (drift up to 3.4e-12 s over 20000 steps of 1 ms), and the loop runs
  while t < stop_time, which gives one extra step when the sum ends a few ULP short; `simulate`
  passes stop_time - h/2, which gives exactly n steps whatever the drift.
- Each row holds the step's start time and the values after that step, so row k-1 is the
  state at t = k*h. `simulate` returns rows k = 1..n with time = k*h; the initial state
  (t = 0) is not observable through simulate_ssp.

`final_values_libcosim` runs the same .ssp with OSP libcosim's own SSP loader
(CosimExecution.from_ssp_file), in a child process since libcosim crashes on a failed
instantiate. It reads the component ParameterBindings itself, so it checks that the bindings
mean to an SSP importer what system.py means.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
from lxml import etree

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim import system
else:
    from . import system

from fmpy import read_model_description
import fmpy.ssp.ssd as fmpy_ssd
from fmpy.ssp.simulation import simulate_ssp

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
SCHEMA_DIR = os.path.join(os.path.dirname(fmpy_ssd.__file__), "schema")
SSD_SCHEMA = "SystemStructureDescription.xsd"
SSV_SCHEMA = "SystemStructureParameterValues.xsd"
SSD_NAME = "SystemStructure.ssd"
SYSTEM_NAME = "sma_loop"


def _ssd(tag):
    return f"{{{NS['ssd']}}}{tag}"


def _ssc(tag):
    return f"{{{NS['ssc']}}}{tag}"


def _ssv(tag):
    return f"{{{NS['ssv']}}}{tag}"


def _variables(dist):
    """Component name -> {variable name: fmpy ScalarVariable}."""
    return {name: {v.name: v for v in read_model_description(system.fmu_path(dist, name)).modelVariables}
            for name in system.FMU_FILES}


def _connector_names(name):
    """The variables of one component that get a connector: connection ends and recorded
    outputs, in a stable order."""
    names = []
    for c in system.CONNECTIONS:
        if c.src == name:
            names.append(c.src_var)
        if c.dst == name:
            names.append(c.dst_var)
    names += [v for comp, v in system.RECORD if comp == name]
    return list(dict.fromkeys(names))


def _connector(parent, variable):
    if variable.causality not in ("input", "output"):
        raise ValueError(f"{variable.name}: only inputs and outputs get connectors, "
                         f"not {variable.causality}")
    if variable.type != "Real":
        raise ValueError(f"{variable.name}: only Real connectors are written, not {variable.type}")
    connector = etree.SubElement(parent, _ssd("Connector"), name=variable.name,
                                 kind=variable.causality)
    etree.SubElement(connector, _ssc("Real"))


def _format_value(kind, value):
    if kind == "Boolean":
        return "true" if value else "false"
    if kind in ("Integer", "Enumeration"):
        return str(int(value))
    return repr(float(value))


def _parameter_binding(parent, name, values, variables):
    bindings = etree.SubElement(parent, _ssd("ParameterBindings"))
    binding = etree.SubElement(bindings, _ssd("ParameterBinding"))
    inline = etree.SubElement(binding, _ssd("ParameterValues"))
    parameter_set = etree.SubElement(inline, _ssv("ParameterSet"), version="1.0", name=name)
    parameters = etree.SubElement(parameter_set, _ssv("Parameters"))
    for var_name, value in values.items():
        kind = variables[var_name].type
        parameter = etree.SubElement(parameters, _ssv("Parameter"), name=var_name)
        etree.SubElement(parameter, _ssv(kind), value=_format_value(kind, value))


def _component(parent, name, values, variables):
    component = etree.SubElement(parent, _ssd("Component"), name=name,
                                 type="application/x-fmu-sharedlibrary",
                                 source=f"resources/{system.FMU_FILES[name]}")
    connectors = etree.SubElement(component, _ssd("Connectors"))
    for var_name in _connector_names(name):
        _connector(connectors, variables[var_name])
    if values:
        _parameter_binding(component, name, values, variables)


def ssd_tree(dist, phi_ref=system.PHI_REF_DEG, stop_time=system.STOP_TIME):
    """The SystemStructure.ssd of the system, as an lxml element."""
    variables = _variables(dist)
    values = system.start_values(phi_ref)
    root = etree.Element(_ssd("SystemStructureDescription"), nsmap=NS, version="1.0",
                         name=SYSTEM_NAME, generationTool="sma-fmu tests/cosim/ssp.py")
    sys_el = etree.SubElement(root, _ssd("System"), name=SYSTEM_NAME,
                              description="SmaPid -> SmaWireThermal -> SmaFinger -> SmaPid (issue #5)")
    elements = etree.SubElement(sys_el, _ssd("Elements"))
    for name in system.FMU_FILES:
        _component(elements, name, values[name], variables[name])
    connections = etree.SubElement(sys_el, _ssd("Connections"))
    for c in system.CONNECTIONS:
        etree.SubElement(connections, _ssd("Connection"), startElement=c.src,
                         startConnector=c.src_var, endElement=c.dst, endConnector=c.dst_var)
    etree.SubElement(root, _ssd("DefaultExperiment"), startTime="0.0", stopTime=repr(float(stop_time)))
    return root


def ssd_bytes(dist, phi_ref=system.PHI_REF_DEG, stop_time=system.STOP_TIME):
    return etree.tostring(ssd_tree(dist, phi_ref, stop_time), xml_declaration=True,
                          encoding="UTF-8", pretty_print=True)


def write_ssp(path, dist, phi_ref=system.PHI_REF_DEG, stop_time=system.STOP_TIME):
    """Writes the .ssp zip (SystemStructure.ssd + resources/*.fmu); returns its path."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(SSD_NAME, ssd_bytes(dist, phi_ref, stop_time))
        for name, file in system.FMU_FILES.items():
            z.write(system.fmu_path(dist, name), f"resources/{file}")
    return path


def _schema(filename):
    return etree.XMLSchema(file=os.path.join(SCHEMA_DIR, filename))


def validation_errors(ssd):
    """Schema errors of an .ssd (bytes): against the SSP 1.0 SSD schema, and of each inline
    ParameterSet against the SSV schema. Empty when valid."""
    root = etree.fromstring(ssd)
    errors = []
    for schema_file, elements in ((SSD_SCHEMA, [root]),
                                  (SSV_SCHEMA, root.findall(".//ssv:ParameterSet", NS))):
        schema = _schema(schema_file)
        for element in elements:
            if not schema.validate(etree.ElementTree(element)):
                errors += [f"{schema_file}: line {e.line}: {e.message}" for e in schema.error_log]
    return errors


def read_ssd_bytes(ssp_path):
    with zipfile.ZipFile(ssp_path) as z:
        return z.read(SSD_NAME)


def _typed(parameter):
    """A parameter value from the .ssd as the Python type of its SSV element."""
    if parameter.type == "Boolean":
        if parameter.value not in ("true", "false", "1", "0"):
            raise ValueError(f"{parameter.name}: not an xs:boolean: {parameter.value!r}")
        return parameter.value in ("true", "1")
    if parameter.type in ("Integer", "Enumeration"):
        return int(parameter.value)
    if parameter.type == "Real":
        return float(parameter.value)
    raise ValueError(f"{parameter.name}: simulate_ssp cannot set a {parameter.type}")


def bound_parameters(ssp_path):
    """{"<component>.<variable>": typed value} from the component ParameterBindings of the
    .ssp, read back with fmpy's own SSD reader (which also checks the schema)."""
    ssd = fmpy_ssd.read_ssd(ssp_path)
    values = {}
    for component in fmpy_ssd.find_components(ssd.system):
        for binding in component.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    values[f"{component.name}.{p.name}"] = _typed(p)
    return values


def parameter_set(ssp_path):
    """The `parameter_set` argument simulate_ssp applies, built from the .ssp's bindings."""
    parameters = [fmpy_ssd.Parameter(name=name, value=value)
                  for name, value in bound_parameters(ssp_path).items()]
    return fmpy_ssd.ParameterSet(name="bindings", parameters=parameters)


def simulate(ssp_path, stop_time=system.STOP_TIME, step_size=system.STEP_SIZE):
    """Runs the .ssp with simulate_ssp; returns rows k = 1..n (time = k*h) with the recorded
    columns (see the module docstring for what simulate_ssp does at the first step)."""
    n_steps = int(round(stop_time / step_size))
    raw = simulate_ssp(ssp_path, start_time=0.0, stop_time=(n_steps - 0.5) * step_size,
                       step_size=step_size, parameter_set=parameter_set(ssp_path))
    if len(raw) != n_steps:
        raise RuntimeError(f"simulate_ssp made {len(raw)} steps, expected {n_steps}")
    step_start = np.arange(n_steps) * step_size
    drift = float(np.max(np.abs(raw["time"] - step_start)))
    if drift > 1e-6 * step_size:
        raise RuntimeError(f"simulate_ssp time drifted by {drift:.3g} s")
    dtype = [("time", float)] + [(col, float) for col in system.RECORD_COLUMNS]
    result = np.empty(n_steps, dtype=dtype)
    result["time"] = (np.arange(n_steps) + 1) * step_size
    for col in system.RECORD_COLUMNS:
        result[col] = raw[col]
    return result


def final_values_libcosim(ssp_path, stop_time=system.STOP_TIME, step_size=system.STEP_SIZE,
                          timeout=120):
    """{column: value at stop_time} of the recorded variables, from libcosim's SSP loader."""
    with tempfile.TemporaryDirectory(prefix="ssp-libcosim-") as tmp:
        with zipfile.ZipFile(ssp_path) as z:
            z.extractall(tmp)
        out = os.path.join(tmp, "final.json")
        proc = subprocess.run([sys.executable, os.path.abspath(__file__), "--libcosim-child", tmp,
                               repr(stop_time), repr(step_size), out],
                              capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            raise RuntimeError(f"libcosim SSP run failed (exit {proc.returncode}):\n"
                               f"{proc.stderr[-4000:]}")
        with open(out) as f:
            return json.load(f)


def _libcosim_child(ssp_dir, stop_time, step_size, out):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    step_ns = round(step_size * 1e9)
    execution = CosimExecution.from_ssp_file(ssp_dir, step_size=step_ns)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    if not execution.simulate_until(round(stop_time * 1e9)):
        sys.exit("libcosim simulate_until failed")
    index = {i.name.decode(): i.index for i in execution.slave_infos()}
    values = {}
    for component, variable in system.RECORD:
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index[component])}
        values[system.column(component, variable)] = observer.last_real_values(
            index[component], [refs[variable]])[0]
    with open(out, "w") as f:
        json.dump(values, f)


def main():
    parser = argparse.ArgumentParser(description="Writes the three-FMU loop as an .ssp, validates "
                                     "its SystemStructure.ssd and runs it with fmpy's simulate_ssp.")
    system.add_run_arguments(parser, os.path.join("out", "three_fmu_loop", "sma_loop.ssp"))
    args = parser.parse_args()
    path = write_ssp(args.out, args.dist, args.phi_ref, args.stop_time)
    errors = validation_errors(read_ssd_bytes(path))
    if errors:
        sys.exit("SystemStructure.ssd is invalid:\n" + "\n".join(errors))
    result = simulate(path, args.stop_time, args.step)
    print(f"wrote {path} (SystemStructure.ssd valid against the SSP 1.0 schema)")
    print(f"simulate_ssp: phi({result['time'][-1]:g} s) = {result['finger.phi'][-1]:.4f} deg")


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "--libcosim-child":
        _libcosim_child(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5])
    else:
        main()
