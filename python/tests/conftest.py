"""Shared by the module's tests: the `strata` command they compare with, and a check after every test
that the Vulkan validation layer (on under ctest: STRATA_VALIDATION=1) reported nothing."""
import os
import subprocess

import pytest

import strata


@pytest.fixture(scope="session")
def strata_command():
    path = os.environ.get("STRATA_COMMAND")
    assert path and os.path.exists(path), "STRATA_COMMAND must name the strata binary (ctest sets it)"
    return path


@pytest.fixture
def run_strata(strata_command):
    def run(*args):
        done = subprocess.run([strata_command, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done
    return run


@pytest.fixture(autouse=True)
def no_validation_messages():
    before = strata._strata.validation_messages()
    yield
    if os.environ.get("STRATA_VALIDATION") == "1":
        assert strata._strata.validation_enabled(), "STRATA_VALIDATION=1 but the layer is off"
    assert strata._strata.validation_messages() == before, "the validation layer reported messages"
