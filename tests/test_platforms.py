"""Every FMU carries a binary for each platform, in the folder FMI says, of that platform's
format and machine, exporting the standard's functions and importing only system libraries
(issue #15, items 1 and 4). Running the binaries is tests/platforms/run.sh (run_all.sh runs
it after pytest): this file only reads them.

The header and import-table readers are binutils' (`objdump -p` for PE, `readelf -d` for
ELF, both target-independent), so no cross toolchain is needed to run these tests."""

import re
import subprocess
import zipfile
from pathlib import Path

import pytest

import fmu_util

# platform (FMI 3.0 tuple) -> (FMI 2.0 folder, extension, what `readelf -h` (ELF) or
# `objdump -f` (PE) says of the machine)
PLATFORMS = {
    "x86_64-linux": ("linux64", "so", "Advanced Micro Devices X86-64"),
    "aarch64-linux": ("aarch64-linux", "so", "AArch64"),
    "x86_64-windows": ("win64", "dll", "pei-x86-64"),
}

# What a Rust cdylib may need on Linux: the C runtime (std is linked in statically).
LINUX_SYSTEM = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "libdl.so.2", "libpthread.so.0",
                "librt.so.1", "ld-linux-x86-64.so.2", "ld-linux-aarch64.so.1"}
# On Windows: DLLs every Windows (8 and later) and Wine ship. Deliberately not
# bcryptprimitives.dll (std's ProcessPrng): Wine 8 and Windows before 10 lack it, so a DLL
# importing it fails to load there (docs/architecture.md, "Platforms").
WINDOWS_SYSTEM = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "api-ms-win-core-synch-l1-2-0.dll",
                  "ws2_32.dll", "advapi32.dll", "userenv.dll"}

FMI2_FUNCTIONS = 34
FMI3_FUNCTIONS = 75


def all_fmus(dist):
    fmus = [(f, 2) for f in fmu_util.fmu_files(dist)] + [(f, 3) for f in fmu_util.fmu_files(Path(dist) / "fmi3")]
    assert len(fmus) == 6, [str(f) for f, _ in fmus]
    return fmus


def member(fmu, version, platform):
    folder2, ext, _ = PLATFORMS[platform]
    folder = folder2 if version == 2 else platform
    return f"binaries/{folder}/{fmu.stem}.{ext}"


def binaries(dist):
    """(fmu, version, platform) for every binary every FMU must carry."""
    return [(f, v, p) for f, v in all_fmus(dist) for p in PLATFORMS]


def tool(*command):
    return subprocess.run(command, capture_output=True, text=True, check=True).stdout


def imports(library, platform):
    """The libraries `library` needs, as its import table (PE) or DT_NEEDED (ELF) names them."""
    if platform.endswith("windows"):
        return re.findall(r"DLL Name: (\S+)", tool("objdump", "-p", str(library)))
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", tool("readelf", "-d", str(library)))


def exports(library, platform):
    if platform.endswith("windows"):
        text = tool("objdump", "-p", str(library))
        table = text.split("[Ordinal/Name Pointer] Table", 1)[1]
        return set(re.findall(r"\]\s+(fmi[23]\w+)", table))
    return {line.split()[-1] for line in tool("nm", "-D", "--defined-only", str(library)).splitlines()
            if line.split() and line.split()[-1].startswith("fmi")}


@pytest.fixture(scope="module")
def extracted(dist, tmp_path_factory):
    """(fmu, version, platform) -> the extracted library."""
    root = tmp_path_factory.mktemp("platform-binaries")
    out = {}
    for fmu, version, platform in binaries(dist):
        with zipfile.ZipFile(fmu) as z:
            name = member(fmu, version, platform)
            assert name in z.namelist(), f"{fmu} has no {name}"
            out[(fmu.stem, version, platform)] = Path(z.extract(name, root / f"fmi{version}" / fmu.stem))
    return out


def test_every_fmu_carries_every_platform_and_nothing_else(dist):
    for fmu, version in all_fmus(dist):
        with zipfile.ZipFile(fmu) as z:
            libraries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
            modes = {n: z.getinfo(n).external_attr >> 16 for n in libraries}
        assert libraries == sorted(member(fmu, version, p) for p in PLATFORMS), fmu
        assert all(m & 0o777 == 0o755 for m in modes.values()), modes


def test_each_binary_is_of_its_folders_platform(extracted):
    for (model, version, platform), library in extracted.items():
        if platform.endswith("windows"):
            header = tool("objdump", "-f", str(library))
        else:
            header = tool("readelf", "-h", str(library))
        assert PLATFORMS[platform][2] in header, f"{model} FMI {version} {platform}: {header}"


def test_imports_only_system_libraries(extracted):
    seen = {}
    for (model, version, platform), library in extracted.items():
        names = imports(library, platform)
        assert names, f"{library}: no import table read"
        allowed = WINDOWS_SYSTEM if platform.endswith("windows") else LINUX_SYSTEM
        foreign = [n for n in names if (n.lower() if platform.endswith("windows") else n) not in allowed]
        assert foreign == [], f"{model} FMI {version} {platform} needs {foreign}"
        seen.setdefault(platform, set()).update(names)
    assert "KERNEL32.dll" in seen["x86_64-windows"]
    assert "libc.so.6" in seen["aarch64-linux"]


def test_no_library_search_path_leads_outside_the_fmu(extracted):
    for (model, version, platform), library in extracted.items():
        if platform.endswith("windows"):
            continue  # a PE file has no search path of its own
        dynamic = tool("readelf", "-d", str(library))
        assert "(RPATH)" not in dynamic and "(RUNPATH)" not in dynamic, f"{library}: {dynamic}"


def test_windows_binaries_carry_no_link_time(extracted):
    """GNU ld writes the link time into a PE file's header and export table unless told not
    to; with it, two builds of one commit give different DLLs and so different FMUs."""
    for (model, version, platform), library in extracted.items():
        if not platform.endswith("windows"):
            continue
        text = tool("objdump", "-p", str(library))
        header = re.search(r"^Time/Date\s+(.+)$", text, re.M)
        exports_stamp = re.search(r"^Time/Date stamp\s+(\S+)", text, re.M)
        assert header and "1970" in header.group(1), f"{model} FMI {version}: {header}"
        assert exports_stamp and int(exports_stamp.group(1), 16) == 0, f"{model} FMI {version}"


def test_each_binary_exports_its_standards_functions(extracted):
    for (model, version, platform), library in extracted.items():
        names = exports(library, platform)
        ours = {n for n in names if n.startswith(f"fmi{version}")}
        assert len(ours) == (FMI2_FUNCTIONS if version == 2 else FMI3_FUNCTIONS), (library, len(ours))


def test_the_guid_is_in_every_binary(dist, extracted):
    for fmu, version in all_fmus(dist):
        root = fmu_util.read_model_description(fmu)
        token = root.get("guid" if version == 2 else "instantiationToken")
        for platform in PLATFORMS:
            data = extracted[(fmu.stem, version, platform)].read_bytes()
            assert token.encode() in data, f"{fmu} {platform}"
