"""UCS and the calibration objective from Python: the same numbers as `creep ucs`, progress
callbacks, interruption."""
import json
import os
import subprocess

import numpy as np
import pytest

import creepdem


@pytest.fixture(scope="module")
def quick(quick_toml):
    return creepdem.load_study(quick_toml)


@pytest.fixture(scope="module")
def ucs_result(quick, cache_dir):
    calls = []
    r = creepdem.ucs(quick, cache_dir=cache_dir, progress=calls.append, progress_interval=0.2)
    return r, calls


def test_ucs_matches_the_cli(quick_toml, cache_dir, ucs_result):
    r, _ = ucs_result
    exe = os.environ.get("CREEPDEM_CREEP_EXE")
    if not exe:
        pytest.skip("CREEPDEM_CREEP_EXE not set")
    out = subprocess.run([exe, "ucs", str(quick_toml), "--cache", str(cache_dir)], check=True, capture_output=True,
                         text=True, env=dict(os.environ, OMP_NUM_THREADS="1")).stdout
    cli = json.loads(out)
    # The CLI prints E with 4 decimals in GPa and sigma_peak with 4 in MPa; steps and cracks exactly.
    assert r["youngs_modulus"] / 1e9 == pytest.approx(cli["E_GPa"], abs=5.1e-5)
    assert r["peak_stress"] / 1e6 == pytest.approx(cli["peak_MPa"], abs=5.1e-5)
    assert r["steps"] == cli["steps"]
    assert (r["tension_cracks"], r["shear_cracks"]) == (cli["tension_cracks"], cli["shear_cracks"])
    assert r["genesis"]["flat_joints"] == cli["flat_joints"]


def test_ucs_series_and_progress(ucs_result):
    r, calls = ucs_result
    s = r["series"]
    assert set(s) == set(r["series_units"]) and r["series_units"]["sigma1"] == "Pa"
    n = len(s["t_dem"])
    assert n > 20 and all(len(v) == n for v in s.values())
    assert np.all(np.diff(s["t_dem"]) >= 0)  # a stage change may repeat the time of a row
    assert s["sigma1"].max() <= r["peak_stress"] * (1 + 1e-12)  # rows sample the curve whose peak is tracked
    assert s["sigma1"].max() > 0.9 * r["peak_stress"]
    assert 5e9 < r["youngs_modulus"] < 60e9
    assert len(calls) >= 2
    t = [c["t_dem"] for c in calls]
    assert t == sorted(t) and calls[-1]["phase"] == "done"


def test_ucs_interrupted_by_the_callback(quick, cache_dir):
    def stop(p):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        creepdem.ucs(quick, cache_dir=cache_dir, progress=stop, progress_interval=0.05)


def test_ucs_rejects_unknown_parameters(quick, cache_dir):
    with pytest.raises(ValueError, match="unknown parameter 'friction'"):
        creepdem.ucs(quick, {"friction": 0.5}, cache_dir=cache_dir)


def test_objective_is_the_ucs(quick, cache_dir, ucs_result):
    obj = creepdem.Objective(quick, cache_dir=str(cache_dir))
    assert obj.specimen_seed == quick.seed
    assert {p["name"] for p in obj.parameters} == {"effective_modulus", "cohesion", "tensile_strength", "control_gap", "mu_max"}
    assert "peak_stress" in {r["name"] for r in obj.responses}
    u, _ = ucs_result
    a = obj({})  # the study as it is
    assert a["feasible"], a["note"]
    assert a["youngs_modulus"] == u["youngs_modulus"]  # bit for bit: one implementation
    assert a["peak_stress"] == u["peak_stress"]
    assert a["lm_to_fj_ratio"] == u["genesis"]["lm_to_fj_ratio"]
    assert (a["tension_cracks"], a["shear_cracks"]) == (u["tension_cracks"], u["shear_cracks"])
    with pytest.raises(ValueError, match="unknown parameter"):
        obj({"cohesoin": 1e6})
