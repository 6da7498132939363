"""Static conformance of every FMU in dist/: what fmpy and fmutool check, plus what they do
not (archive layout, exported symbols, linked libraries, value references, ordering of
InitialUnknowns, `initial` on inputs, the GUID in the binary)."""

import subprocess
import sys
import zipfile
from collections import Counter

from fmpy.validation import validate_fmu

import fmu_util

# The FMI 2.0 functions a Co-Simulation FMU must export (spec 2.3: all of them, even
# those for capabilities it lacks): 25 common + 9 Co-Simulation.
FMI2_CS_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging",
    "fmi2Instantiate", "fmi2FreeInstance", "fmi2SetupExperiment",
    "fmi2EnterInitializationMode", "fmi2ExitInitializationMode",
    "fmi2Terminate", "fmi2Reset",
    "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString",
    "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString",
    "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}

# What a Rust cdylib may link: the C runtime only (std is static).
SYSTEM_LIBRARIES = {"libc", "libm", "libgcc_s", "libdl", "libpthread", "librt", "linux-vdso"}


def run(*command):
    return subprocess.run(command, capture_output=True, text=True)


def test_the_function_list_has_34_names():
    assert len(FMI2_CS_FUNCTIONS) == 34


def test_fmpy_validate_finds_no_problems(fmu):
    assert validate_fmu(str(fmu)) == []


def test_fmpy_cli_validate_exits_zero(fmu):
    result = run(sys.executable, "-m", "fmpy", "validate", str(fmu))
    assert result.returncode == 0, result.stdout + result.stderr


def test_fmutool_check_passes(fmu):
    result = run(sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmutool",
                 "-input", str(fmu), "-check")
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert [line for line in output.splitlines() if line.startswith("ERROR")] == []
    assert "compliant with FMI-2.0" in output
    assert "No semantic error" in output


def test_zip_layout(fmu):
    root = fmu_util.read_model_description(fmu)
    with zipfile.ZipFile(fmu) as z:
        infos = z.infolist()
    names = [i.filename for i in infos]
    for info in infos:
        assert not info.filename.startswith(("./", "/")), info.filename
        assert "\\" not in info.orig_filename, info.orig_filename
        assert info.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED), info.filename
    assert "modelDescription.xml" in names
    assert fmu_util.library_member(root) in names
    assert "documentation/index.html" in names


def test_library_is_executable_in_the_archive(fmu):
    root = fmu_util.read_model_description(fmu)
    with zipfile.ZipFile(fmu) as z:
        mode = z.getinfo(fmu_util.library_member(root)).external_attr >> 16
    assert mode & 0o777 == 0o755, oct(mode)


def test_model_identifier_matches_the_file_name(fmu):
    assert fmu_util.model_identifier(fmu_util.read_model_description(fmu)) == fmu.stem


def test_exports_exactly_the_34_fmi2_functions(fmu, tmp_path):
    library = fmu_util.extract_library(fmu, tmp_path)
    exported = fmu_util.defined_dynamic_symbols(library)
    fmi2 = {s for s in exported if s.startswith("fmi2")}
    assert sorted(FMI2_CS_FUNCTIONS - fmi2) == [], "missing"
    assert sorted(fmi2 - FMI2_CS_FUNCTIONS) == [], "unexpected"


def test_links_only_system_libraries(fmu, tmp_path):
    library = fmu_util.extract_library(fmu, tmp_path)
    names = fmu_util.linked_library_names(library)
    assert names, "ldd listed nothing"
    foreign = [n for n in names if n not in SYSTEM_LIBRARIES and not n.startswith("ld-linux")]
    assert foreign == []


def test_no_undefined_symbols(fmu, tmp_path):
    library = fmu_util.extract_library(fmu, tmp_path)
    assert fmu_util.undefined_symbol_lines(library) == []


def test_value_references_unique_per_base_type(fmu):
    variables = fmu_util.scalar_variables(fmu_util.read_model_description(fmu))
    counts = Counter((fmu_util.base_type(v), v.get("valueReference")) for v in variables)
    assert [key for key, n in counts.items() if n > 1] == []


def test_value_references_unique_across_types(fmu):
    # The project's rule, stricter than the spec: a VR alone names a variable.
    variables = fmu_util.scalar_variables(fmu_util.read_model_description(fmu))
    counts = Counter(v.get("valueReference") for v in variables)
    assert [vr for vr, n in counts.items() if n > 1] == []


def test_initial_unknowns_sorted_without_duplicates(fmu):
    indices = fmu_util.unknown_indices(fmu_util.read_model_description(fmu), "InitialUnknowns")
    assert indices == sorted(set(indices))


def test_outputs_sorted_without_duplicates(fmu):
    indices = fmu_util.unknown_indices(fmu_util.read_model_description(fmu), "Outputs")
    assert indices == sorted(set(indices))


def test_inputs_have_no_initial(fmu):
    variables = fmu_util.scalar_variables(fmu_util.read_model_description(fmu))
    inputs = [v for v in variables if v.get("causality") == "input"]
    assert [v.get("name") for v in inputs if v.get("initial") is not None] == []


def test_guid_is_set_and_compiled_into_the_library(fmu, tmp_path):
    guid = fmu_util.read_model_description(fmu).get("guid")
    assert guid and guid.strip()
    library = fmu_util.extract_library(fmu, tmp_path)
    assert guid.encode() in library.read_bytes()
