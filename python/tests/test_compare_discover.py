"""compare and discover as functions returning their summaries."""
import json
import math

import pytest

import creepdem


def test_compare_a_dem_run(tmp_path, quick_run):
    s = creepdem.compare(tmp_path / "cmp", data=quick_run / "results.h5", reference_kind="dem",
                         models=["burgers"], plots=False, max_fit_points=400)
    assert s["reference_kind"] == "dem" and s["rows"] > 50
    assert [m["model"] for m in s["models"]] == ["burgers"]
    m = s["models"][0]
    assert set(m["parameters"]) and all(math.isfinite(v) for v in m["parameters"].values())
    assert 0 <= m["rmse"] < 1 and m["stages"]
    assert s["ranking"] == ["burgers"]
    assert m["hold_rates"] and all(h["stage"] >= 1 and isinstance(h["fails"], bool) for h in m["hold_rates"])
    assert math.isfinite(m["bic"]) and m["free_parameters"] == 4
    assert (tmp_path / "cmp" / "report.md").exists()
    assert "report.md" in s["files"]


def test_compare_bad_input(tmp_path):
    with pytest.raises(ValueError):
        creepdem.compare(tmp_path / "x")  # neither data nor mapping
    with pytest.raises(Exception):
        creepdem.compare(tmp_path / "x", data=tmp_path / "missing.csv")
    assert not (tmp_path / "x").exists()


def test_discover_z3leine(tmp_path, source_dir):
    mapping = source_dir / "studies" / "lab" / "z3leine.toml"
    if not (source_dir.parent / "shared" / "data" / "external" / "z3leine-cyclic-shell").exists():
        pytest.skip("the Z3 Leine record (shared/data/external) is not beside the repository")
    d = creepdem.discover(tmp_path / "disc", mapping=mapping, base="burgers", bootstrap=2, max_fit_points=300,
                          plots=False)
    on_disk = json.loads((tmp_path / "disc" / "summary.json").read_text())
    assert d == on_disk
    assert d["base"] == "burgers"
