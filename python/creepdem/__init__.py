"""creepdem: bonded-particle DEM creep tests (flat joints + linear contacts, rate-process friction).

A thin layer over the C++ library (creepdem._core): every number is computed there. SI units
throughout, compression positive. Guide: docs/python.md.
"""
import json as _json
import os as _os

from ._core import (  # noqa: F401
    InputError,
    Objective,
    RunInterrupted,
    Study,
    StudyError,
    __version__,
    git_describe,
    parse_study,
)
from . import _core


class Results(dict):
    """A run record as NumPy arrays: ``series`` (column name -> array), ``stages``, ``cracks``
    (name -> array), ``snapshots`` (list of dicts with ``particles`` and ``contacts``), and the
    summary (``youngs_modulus``, ``peak_stress``, ``failure``, ``genesis``, ``provenance``, ...).
    Keys are also attributes."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def load_study(path):
    """Read and validate a study file (studies/README.md). StudyError (a ValueError) lists every
    violation as "file:line:column: key = value: constraint" in its ``messages``."""
    return _core.load_study(_os.fspath(path))


def _study(study):
    return study if isinstance(study, Study) else load_study(_os.fspath(study))


def ucs(study, parameters=None, cache_dir=".creepdem-cache", threads=0, progress=None, log=None,
        progress_interval=1.0):
    """UCS test of the study's specimen to failure (``creep ucs``). ``parameters``: the calibration
    overrides in SI (effective_modulus, cohesion, tensile_strength, control_gap, temperature).
    ``progress(dict)`` is called about every ``progress_interval`` wall seconds; Ctrl-C stops
    the test. Returns E, sigma_peak, crack counts and the sampled ``series``."""
    return Results(_core.ucs(_study(study), parameters or {}, _os.fspath(cache_dir), threads, progress, log,
                             progress_interval))


def run(study, out_dir, resume=False, cache_dir="", threads=0, checkpoint_interval=0.0, progress=None, log=None,
        progress_interval=1.0):
    """The creep test into ``out_dir`` (``creep run``): results.h5, results.xdmf, report/ (report.md and
    figures/). Ctrl-C (or an exception in ``progress``) stops it between two chunks with the
    checkpoint kept in ``out_dir.partial/``; ``resume=True`` continues from it. Returns the
    record as Results (plus ``out_dir``)."""
    return Results(_core.run(_study(study), _os.fspath(out_dir), resume, _os.fspath(cache_dir), threads,
                             checkpoint_interval, progress, log, progress_interval))


def read_results(path):
    """A results.h5 (written by ``creep run``) as Results, read through the library's HDF5 layer."""
    return Results(_core.read_results(_os.fspath(path)))


def read_trace(path):
    """A calibration's trace.csv: column name (as in the header) -> array; ``stage`` and ``note``
    as lists of strings."""
    return _core.read_trace(_os.fspath(path))


def compare(out_dir, data="", mapping="", reference_kind="lab", models=(), loss="none", max_fit_points=2000,
            plots=True, per_hold=True, lateral=True):
    """Fit the continuum models to a record and write the report (the ``compare`` CLI);
    returns the summary (fits, per-stage errors, per-hold fits) as a dict.
    ``reference_kind="dem"`` with ``data=results.h5`` compares against a DEM run."""
    return _core.compare(_os.fspath(out_dir), reference_kind, _os.fspath(data), _os.fspath(mapping), list(models),
                         loss, max_fit_points, plots, per_hold, lateral)


def discover(out_dir="", data="", mapping="", reference_kind="lab", base="burgers", study=None, cache_dir="",
             effects=(), max_fit_points=600, bootstrap=10, seed=1, plots=True):
    """The discrepancy workflow (the ``discover`` CLI); returns its summary.json as a dict and,
    when ``out_dir`` is given, writes the report there. ``base="dem"`` with a study runs the DEM
    as the base model."""
    if study is not None:
        study = _study(study)
    return _json.loads(_core.discover_json(_os.fspath(out_dir), reference_kind, _os.fspath(data),
                                           _os.fspath(mapping), base, study, _os.fspath(cache_dir), list(effects),
                                           max_fit_points, bootstrap, seed, plots))
