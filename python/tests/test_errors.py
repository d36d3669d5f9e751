"""Errors of the library as Python exceptions with their place: decks (file, line,
column, card, field), mass, run stages, bad arguments."""

from __future__ import annotations

import pytest

import seaload
from conftest import FIXTURES


def test_bad_deck_names_file_line_column_and_field(tmp_path):
    deck = tmp_path / "bad.bdf"
    deck.write_text(
        "BEGIN BULK\n"
        "GRID,1,,0.,0.,0.\n"
        "GRID,2,,1.x,0.,0.\n"
        "ENDDATA\n"
    )
    with pytest.raises(seaload.DeckError) as e:
        seaload.read_model(deck)
    err = e.value
    assert err.file == str(deck)
    assert err.line == 3
    assert err.column == 9
    assert err.card == "GRID"
    assert err.field is not None
    assert f"{deck}:3:9" in str(err)


def test_a_missing_deck_is_a_deck_error(tmp_path):
    with pytest.raises(seaload.DeckError) as e:
        seaload.read_model(tmp_path / "nothing.bdf")
    assert e.value.file == str(tmp_path / "nothing.bdf")


def test_unread_mass_is_refused_unless_allowed(tmp_path):
    deck = tmp_path / "cmass.bdf"
    deck.write_text(
        "BEGIN BULK\n"
        "GRID,1,,0.,0.,0.\n"
        "GRID,2,,1.,0.,0.\n"
        "CONM2,10,1,,100.\n"
        "CMASS1,11,5,2,3\n"
        "PMASS,5,50.\n"
        "ENDDATA\n"
    )
    m = seaload.read_model(deck)
    with pytest.raises(seaload.MassError, match="CMASS1"):
        m.mass
    allowed = seaload.read_model(deck, allow_unread_mass=True)
    assert allowed.mass["total_kg"] == pytest.approx(100.0)


def test_a_run_on_a_bad_deck_raises_the_deck_error(tmp_path):
    deck = tmp_path / "bad.bdf"
    deck.write_text("BEGIN BULK\nGRID,1,,0.,0.,zero\nENDDATA\n")
    config = seaload.Config(model={"path": str(deck)})
    with pytest.raises(seaload.DeckError) as e:
        seaload.run(config, until="model", progress=False)
    assert e.value.line == 2


def test_a_stage_failure_is_a_run_error(tmp_path):
    # a plate of beams alone has no outer shell
    deck = tmp_path / "beams.bdf"
    deck.write_text(
        "BEGIN BULK\n"
        "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
        "CBAR,1,1,1,2,0.,0.,1.\n"
        "PBAR,1,1,0.01,1e-6,1e-6,1e-6\n"
        "MAT1,1,2.1e11,,0.3,7850.\n"
        "ENDDATA\n"
    )
    with pytest.raises(seaload.RunError) as e:
        seaload.run(seaload.Config(model={"path": str(deck)}), until="model", progress=False)
    assert e.value.stage == "model"


def test_check_of_a_bad_load_deck(tmp_path):
    loads = tmp_path / "loads.bdf"
    loads.write_text("BEGIN BULK\nFORCE,1,999999,,1.,0.,0.,1.\nENDDATA\n")
    with pytest.raises(seaload.SealoadError):
        seaload.check(FIXTURES / "barge.bdf", loads)


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="units"):
        seaload.read_model(FIXTURES / "barge.bdf", units="furlongs")
    with pytest.raises(ValueError, match="tolerance"):
        seaload.check(FIXTURES / "barge.bdf", FIXTURES / "barge.bdf", tolerance=-1.0)
    with pytest.raises(TypeError, match="progress"):
        seaload.run(progress=42)
