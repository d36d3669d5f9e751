"""Config: the TOML file's keys and checks, from a file, a text or keyword arguments;
problems raise ConfigError with the file, line, column and dotted key."""

from __future__ import annotations

import pytest

import seaload


def test_bad_value_in_a_file_names_line_and_column(tmp_path):
    path = tmp_path / "ship.toml"
    path.write_text('[model]\nfixture = "barge"\n\n[sea]\nhs = 6.0\ntp = -3.0\n')
    with pytest.raises(seaload.ConfigError) as e:
        seaload.Config.from_toml(path)
    err = e.value
    assert err.file == str(path)
    assert (err.line, err.column) == (6, 6)
    assert err.key == "sea.tp"
    assert f"{path}:6:6: sea.tp:" in str(err)
    assert isinstance(err, ValueError) and isinstance(err, seaload.SealoadError)


def test_every_problem_is_reported_in_file_order(tmp_path):
    path = tmp_path / "ship.toml"
    path.write_text("[sea]\nhs = -1.0\n\n[simulation]\ndt = 0.0\n")
    with pytest.raises(seaload.ConfigError) as e:
        seaload.Config.from_toml(path)
    keys = [(p["key"], p["line"]) for p in e.value.problems]
    assert keys == [("sea.hs", 2), ("simulation.dt", 5)]


def test_unknown_key_and_wrong_type_are_refused_where_they_are():
    with pytest.raises(seaload.ConfigError) as e:
        seaload.Config.from_str("[sea]\nheight = 3.0\n", name="mine.toml")
    assert e.value.line == 2 and e.value.file == "mine.toml"
    assert "height" in str(e.value)
    with pytest.raises(seaload.ConfigError) as e:
        seaload.Config.from_str('[simulation]\nduration = "long"\n')
    assert e.value.line == 2


def test_keyword_sections_are_checked_the_same_way():
    c = seaload.Config(model={"fixture": "barge"}, sea={"hs": 4.0, "tp": 9.0})
    d = c.to_dict()
    assert d["sea"]["hs"] == 4.0 and d["model"]["fixture"] == "barge"
    # a default filled in
    assert d["environment"]["rho"] == 1025.0
    with pytest.raises(seaload.ConfigError) as e:
        seaload.Config(sea={"hs": -1.0})
    assert e.value.key == "sea.hs" and e.value.line is None
    with pytest.raises(seaload.ConfigError, match="unknown field"):
        seaload.Config(sea={"significant_height": 4.0})
    with pytest.raises(seaload.ConfigError):
        seaload.Config(nonsense={"a": 1})
    with pytest.raises(TypeError, match="sea.hs"):
        seaload.Config(sea={"hs": object()})


def test_to_toml_reads_back_to_the_same_configuration():
    c = seaload.Config(model={"fixture": "wigley"}, simulation={"duration": 50.0})
    again = seaload.Config.from_str(c.to_toml())
    assert again.to_dict() == c.to_dict()
