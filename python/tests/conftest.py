"""Shared fixtures of the Python tests (run by ctest, python/CMakeLists.txt).

CREEPDEM_SOURCE_DIR: the repository; CREEPDEM_TEST_CACHE: the genesis cache shared by the
tests; CREEPDEM_QUICK_RUN: result directory of the quick study written by `creep run` (ctest
fixture), so the Python side is checked against the CLI's files."""
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("CREEPDEM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def quick_toml(source_dir):
    return source_dir / "studies" / "quick.toml"


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory):
    env = os.environ.get("CREEPDEM_TEST_CACHE")
    return pathlib.Path(env) if env else tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="session")
def quick_run():
    env = os.environ.get("CREEPDEM_QUICK_RUN")
    if not env or not (pathlib.Path(env) / "results.h5").exists():
        pytest.skip("CREEPDEM_QUICK_RUN (the ctest fixture's `creep run` of studies/quick.toml) is not there")
    return pathlib.Path(env)
