"""Small helpers the FMU tests share: where the FMUs are, what is inside them, and what
the system tools (nm, ldd) say about their binaries."""

import os
import subprocess
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def dist_dir():
    """The directory with the .fmu files: $SMA_FMU_DIST if set, else <repo>/dist."""
    return Path(os.environ.get("SMA_FMU_DIST", REPO / "dist"))


def fmu_files(directory):
    """Every .fmu in `directory`, sorted by name."""
    return sorted(Path(directory).glob("*.fmu"))


def build_dist():
    """Runs the packaging binary, which rebuilds stale FMU libraries and rewrites dist/."""
    subprocess.run(["cargo", "run", "--release", "-p", "packaging", "--", "--no-demo"], cwd=REPO, check=True)


def extract(fmu, destination):
    """Unzips `fmu` into `destination` and returns that directory."""
    with zipfile.ZipFile(fmu) as z:
        z.extractall(destination)
    return Path(destination)


def read_model_description(fmu):
    """The root element of the FMU's modelDescription.xml."""
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def model_identifier(root):
    return root.find("CoSimulation").get("modelIdentifier")


def library_member(root):
    """Where FMI 2.0 puts the Linux x86_64 binary of this FMU."""
    return f"binaries/linux64/{model_identifier(root)}.so"


def extract_library(fmu, destination):
    """Unzips only the FMU's shared library and returns its path."""
    member = library_member(read_model_description(fmu))
    with zipfile.ZipFile(fmu) as z:
        return Path(z.extract(member, destination))


def defined_dynamic_symbols(library):
    """Names `nm -D --defined-only` lists for `library`."""
    out = subprocess.run(["nm", "-D", "--defined-only", str(library)],
                         capture_output=True, text=True, check=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


def ldd_lines(library, *flags):
    """The lines `ldd [flags] library` prints (stdout and stderr, where -r reports)."""
    result = subprocess.run(["ldd", *flags, str(library)], capture_output=True, text=True)
    return [line.strip() for line in (result.stdout + result.stderr).splitlines() if line.strip()]


def linked_library_names(library):
    """Base names of what `ldd` lists, without versions: libc, ld-linux-x86-64, linux-vdso."""
    names = []
    for line in ldd_lines(library):
        first = os.path.basename(line.split()[0])
        names.append(first.split(".so")[0])
    return names


def undefined_symbol_lines(library):
    """What `ldd -r` reports as undefined (symbols no loaded library provides)."""
    return [line for line in ldd_lines(library, "-r") if "undefined symbol" in line]


def scalar_variables(root):
    return root.find("ModelVariables").findall("ScalarVariable")


def base_type(variable):
    """The FMI 2.0 base type; Enumeration shares Integer's value references."""
    tag = variable[0].tag
    return "Integer" if tag == "Enumeration" else tag


def unknown_indices(root, section):
    """The 1-based indices listed in ModelStructure/<section>, in document order."""
    element = root.find(f"ModelStructure/{section}")
    if element is None:
        return []
    return [int(u.get("index")) for u in element.findall("Unknown")]
