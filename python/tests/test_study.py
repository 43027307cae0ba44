"""Studies from Python: loading, the file:line:key errors as exceptions, overrides."""
import pytest

import creepdem


def test_load_quick(quick_toml):
    s = creepdem.load_study(quick_toml)
    assert s.name == "quick"
    assert s.seed == 7
    assert [st["stress"] for st in s.stages] == [3.3e6, 6.6e6, 9.9e6]  # MPa in the file, Pa here
    assert s.stages[0]["lab_duration"] == 100.0 * 3600.0
    assert s.friction_law == "rpt_creep"
    assert s.particle_count > 100


def test_errors_name_file_line_and_key(tmp_path, quick_toml):
    text = quick_toml.read_text().replace("porosity = 0.16", "porosity = -0.2")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("porosity"))
    with pytest.raises(creepdem.StudyError) as e:
        creepdem.load_study(bad)
    assert isinstance(e.value, ValueError)
    assert any(m.startswith(f"{bad}:{line}:") and "porosity" in m and "-0.2" in m for m in e.value.messages), \
        e.value.messages
    assert str(bad) in str(e.value)


def test_syntax_error_has_position(tmp_path):
    bad = tmp_path / "syntax.toml"
    bad.write_text("schema_version = 1\nname = \"x\nseed = 1\n")
    with pytest.raises(creepdem.StudyError) as e:
        creepdem.load_study(bad)
    assert f"{bad}:2:" in str(e.value)


def test_missing_file():
    with pytest.raises(creepdem.StudyError, match="cannot open"):
        creepdem.load_study("no/such/study.toml")


def test_with_settings_is_validated_like_a_file(quick_toml):
    s = creepdem.load_study(quick_toml)
    t = s.with_settings({"test.stage[1].stress_MPa": 7.5, "contacts.flat_joint.cohesion_MPa": 40,
                         "test.continue_to_failure": True, "name": "quick-py"})
    assert t.name == "quick-py"
    assert [st["stress"] for st in t.stages] == [3.3e6, 7.5e6, 9.9e6]
    assert "cohesion_MPa = 40" in t.text
    assert s.stages[1]["stress"] == 6.6e6  # the original is unchanged
    with pytest.raises(creepdem.StudyError) as e:
        s.with_settings({"contacts.flat_joint.cohesion_MPa": -1.0})
    assert any("cohesion_MPa" in m and "-1" in m for m in e.value.messages), e.value.messages
    with pytest.raises(creepdem.StudyError, match="out of range"):
        s.with_settings({"test.stage[3].stress_MPa": 1.0})
    with pytest.raises(creepdem.StudyError, match="not an array of tables"):
        s.with_settings({"sample[0].width_mm": 1.0})
    with pytest.raises(TypeError):
        s.with_settings({"sample.width_mm": [1, 2]})


def test_unknown_key_is_rejected(quick_toml):
    s = creepdem.load_study(quick_toml)
    with pytest.raises(creepdem.StudyError) as e:
        s.with_settings({"sample.widht_mm": 20.0})
    assert any("widht_mm" in m for m in e.value.messages), e.value.messages
