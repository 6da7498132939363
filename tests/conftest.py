"""Shared fixtures: fresh FMUs in dist/, once per session.

By default the session runs `cargo run --release -p packaging` first, so the tests never
see a stale .fmu. With SMA_FMU_DIST=<dir> the FMUs already in <dir> are used as they are.
"""

import functools
import os

import pytest

import fmu_util


@functools.cache
def fresh_fmus():
    """The .fmu files to test, packaging them first unless SMA_FMU_DIST is set."""
    if "SMA_FMU_DIST" not in os.environ:
        fmu_util.build_dist()
    fmus = fmu_util.fmu_files(fmu_util.dist_dir())
    if not fmus:
        raise RuntimeError(f"no .fmu files in {fmu_util.dist_dir()}")
    return tuple(fmus)


@pytest.fixture(scope="session")
def dist():
    """The directory holding fresh FMUs."""
    fresh_fmus()
    return fmu_util.dist_dir()


def pytest_generate_tests(metafunc):
    # Parametrising needs the FMU list at collection time, so packaging runs here, once.
    if "fmu" in metafunc.fixturenames:
        fmus = fresh_fmus()
        metafunc.parametrize("fmu", fmus, ids=[f.stem for f in fmus])
