"""seaload.run on the built-in barge, to the checked load decks: the typed results
against the run's own files (hydro.json, timeseries.csv, sections.csv) and the summary,
the event load cases against gravity, and seaload.check against the run's check."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest

import seaload
from conftest import BARGE


def test_runs_to_the_check_and_passes(barge_run):
    assert barge_run.passed
    s = barge_run.summary
    assert s["status"] == "complete"
    assert s["command"] == "loads"
    assert set(s["timings_s"]["stages"]) >= {"model", "hydro", "transfer", "timedomain", "events", "check"}
    # nothing was written: the files are in memory
    assert barge_run.output_dir is None
    assert "loads.bdf" in barge_run.files and "summary.json" in barge_run.files
    assert json.loads(barge_run.file("summary.json"))["status"] == s["status"]


def test_event_nodal_forces_balance_gravity_as_the_summary_says(barge_run):
    s = barge_run.summary
    mass = barge_run.balance["mass_kg"]
    events = barge_run.events
    assert len(events) == len(s["events"]["events"]) == 2
    for ev, rec in zip(events, s["events"]["events"]):
        assert ev.case_id == rec["case"] and ev.label == rec["label"]
        assert ev.time_s == pytest.approx(rec["time_s"], abs=1e-12)
        f = ev.forces
        assert f.shape == (len(ev.node_ids), 6)
        resultant = f[:, :3].sum(axis=0)
        # the summary's gravity on the nodal masses, body axes = model axes (N)
        gravity = next(c for c in rec["nodal_against_simulation"] if c["component"] == "gravity")
        weight = np.asarray(gravity["nodal"][:3])
        scale = np.linalg.norm(weight)
        np.testing.assert_allclose(resultant, -weight, rtol=0, atol=1e-9 * scale)
        # and the GRAV card the decks write carries the same gravity
        np.testing.assert_allclose(mass * ev.gravity_m_s2, weight, rtol=0, atol=1e-9 * scale)
        assert ev.midship_vbm_nm == pytest.approx(rec["midship_vbm_nm"], rel=1e-12)


def test_hydro_database_matches_hydro_json(barge_run, tmp_path):
    h = barge_run.hydro
    data = json.loads(barge_run.file("hydro.json"))
    assert h.index_order == data["index_order"] == "force,motion"
    # zero speed: every pair meets the hull at its own frequency
    assert h.speed_m_s == data["speed_m_s"] == 0.0
    np.testing.assert_array_equal(h.encounter_omega, np.array(data["encounter_omega"]))
    assert h.encounter_omega.shape == (len(data["omega"]), len(data["heading_deg"]))
    np.testing.assert_array_equal(h.encounter_omega[:, 0], h.omega)
    assert h.added_mass_encounter.shape == (len(data["omega"]), len(data["heading_deg"]), 6, 6)
    np.testing.assert_array_equal(h.added_mass_encounter[:, 0], h.added_mass)
    np.testing.assert_array_equal(h.damping_inf, np.zeros((6, 6)))
    np.testing.assert_array_equal(h.omega, data["omega"])
    np.testing.assert_array_equal(h.heading_deg, data["heading_deg"])
    assert h.added_mass.shape == (len(data["omega"]), 6, 6)
    # one coefficient each, by their file index order
    assert h.added_mass[3, 2, 4] == data["added_mass"][3][2][4]
    assert h.damping[5, 4, 4] == data["damping"][5][4][4]
    ex = data["excitation"]
    assert h.excitation.dtype == np.complex128
    assert h.excitation[2, 0, 2] == complex(ex["re"][2][0][2], ex["im"][2][0][2])
    assert h.rao is not None and h.rao.shape == h.excitation.shape
    # the same file read back
    path = tmp_path / "hydro.json"
    path.write_bytes(barge_run.file("hydro.json"))
    again = seaload.read_hydro(path)
    np.testing.assert_array_equal(again.added_mass, h.added_mass)
    np.testing.assert_array_equal(again.excitation, h.excitation)


def test_a_run_at_speed_has_its_speed_terms(barge_config):
    # the barge at 8 kn, up to the BEM: the database says the speed, and its parts by
    # powers of U recombine to its coefficients at that speed
    config = seaload.Config(**{**BARGE, "simulation": {**BARGE["simulation"], "speed_kn": 8.0}})
    h = seaload.run(config, until="hydro", progress=False, cache=False).hydro
    u = 8.0 * 1852.0 / 3600.0
    assert h.speed_m_s == pytest.approx(u, rel=1e-15)
    st = h.speed_terms
    assert set(st) == {
        "added_mass_u0", "damping_u0", "added_mass_u1", "damping_u1",
        "added_mass_u2", "damping_u2", "damping_inf_u1", "force_inf_u2",
    }
    for name, full in [("added_mass", h.added_mass), ("damping", h.damping)]:
        parts = st[name + "_u0"] + u * st[name + "_u1"] + u * u * st[name + "_u2"]
        assert parts.shape == full.shape == (len(h.omega), 6, 6)
        np.testing.assert_allclose(parts, full, rtol=0, atol=1e-9 * np.abs(full).max())
    np.testing.assert_allclose(u * st["damping_inf_u1"], h.damping_inf, rtol=1e-12, atol=0)
    # head seas meet the barge above its frequency: ω_e = ω + ω²U/g
    np.testing.assert_allclose(
        h.encounter_omega[:, 0], h.omega + h.omega**2 * u / 9.81, rtol=1e-12
    )
    # one heading: the run solved the radiation at those encounter frequencies, and
    # its matrices are the pairs'
    np.testing.assert_array_equal(h.radiation_omega, h.encounter_omega[:, 0])
    np.testing.assert_array_equal(h.added_mass, h.added_mass_encounter[:, 0])
    # at zero speed there are none, and the radiation is on the grid itself
    zero = seaload.run(barge_config, until="hydro", progress=False, cache=False).hydro
    assert zero.speed_terms is None
    np.testing.assert_array_equal(zero.radiation_omega, zero.omega)


def test_timeseries_matches_the_csv(barge_run):
    ts = barge_run.timeseries(as_frame=False)
    rows = list(csv.reader(io.StringIO(barge_run.file("timeseries.csv").decode())))
    head, body = rows[0], np.array(rows[1:], dtype=float)
    assert list(ts) == head
    for k, name in enumerate(head):
        np.testing.assert_array_equal(ts[name], body[:, k])
    assert barge_run.timeseries_runs[0] == "struct nonlinear"
    other = barge_run.timeseries("struct linear", as_frame=False)
    assert len(other["t"]) == len(ts["t"])
    with pytest.raises(ValueError, match="no time-domain run"):
        barge_run.timeseries("no such run")


def test_sections_match_sections_csv(barge_run):
    rows = list(csv.DictReader(io.StringIO(barge_run.file("sections.csv").decode())))
    for ev, sec in zip(barge_run.events, barge_run.sections):
        mine = [r for r in rows if int(r["case"]) == ev.case_id]
        assert len(mine) == len(sec["x_m"]) > 0
        got = np.array([float(r["vertical_bending_nm"]) for r in mine])
        # the CSV keeps 10 significant digits
        np.testing.assert_allclose(sec["vertical_bending_nm"], got, rtol=1e-9, atol=1e-3)
        np.testing.assert_array_equal(ev.sections["x_m"], sec["x_m"])


def test_check_of_the_written_decks_agrees_with_the_run(barge_run, tmp_path):
    check = barge_run.check
    assert check == json.loads(barge_run.file("check.json"))
    by_deck = {r["loads"].split("/")[-1]: r for r in check["decks"]}
    assert check["pass"] and check["sections"]
    for name in barge_run.decks:
        path = tmp_path / name
        path.write_bytes(barge_run.file(name))
        # the built-in ship's decks hold the model: the deck is model and loads at once
        report = seaload.check(path, path)
        assert report["pass"]
        ours = by_deck[name]
        assert len(report["load_cases"]) == len(ours["load_cases"]) == 2
        for a, b in zip(report["load_cases"], ours["load_cases"]):
            assert a["id"] == b["id"]
            assert a["imbalance_ratio"] < 1e-9
            np.testing.assert_allclose(a["applied_force"], b["applied_force"], rtol=0, atol=1e-6 * a["load_magnitude"])


def test_until_stops_early_and_says_what_is_missing(barge_config):
    r = seaload.run(barge_config, until="balance", progress=False, cache=False)
    assert r.balance["converged"]
    assert r.balance["hydrostatic_stiffness"].shape == (6, 6)
    with pytest.raises(ValueError, match="stopped after stage balance"):
        r.hydro
    with pytest.raises(ValueError, match="unknown stage"):
        seaload.run(barge_config, until="everything", progress=False)


def test_progress_callback_hears_every_stage(barge_config, tmp_path):
    events = []
    r = seaload.run(
        barge_config,
        until="transfer",
        output_dir=tmp_path / "out",
        progress=events.append,
        cache_dir=tmp_path / "cache",
    )
    started = [e["stage"] for e in events if e["event"] == "stage_started"]
    finished = [e["stage"] for e in events if e["event"] == "stage_finished"]
    assert started == finished == ["model", "balance", "mesh", "hydro", "transfer"]
    assert any(e["event"] == "progress" and e["stage"] == "hydro" for e in events)
    # the files went to the folder, whole
    out = tmp_path / "out"
    assert (out / "hydro.json").is_file() and (out / "summary.json").is_file()
    assert r.output_dir == out
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]
    # the folder has files now: refused without overwrite
    with pytest.raises(ValueError, match="has files in it"):
        seaload.run(barge_config, until="model", output_dir=out, progress=False)
    seaload.run(barge_config, until="model", output_dir=out, progress=False, overwrite=True)


def test_a_failing_callback_stops_the_run(barge_config):
    def boom(event):
        if event["event"] == "stage_finished":
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        seaload.run(barge_config, progress=boom, cache=False)


def test_timeseries_is_a_frame_with_pandas(barge_run):
    pd = pytest.importorskip("pandas", reason="the frame needs pandas")
    frame = barge_run.timeseries()
    assert isinstance(frame, pd.DataFrame)
    columns = barge_run.timeseries(as_frame=False)
    assert list(frame.columns) == list(columns)
    np.testing.assert_array_equal(frame["heave"].to_numpy(), columns["heave"])


def test_progress_true_draws_tqdm_bars(barge_config, capsys):
    pytest.importorskip("tqdm", reason="the bars need tqdm")
    seaload.run(barge_config, until="mesh", progress=True, cache=False)
    err = capsys.readouterr().err
    # a line per finished stage, written through tqdm
    for stage in ["[1/3] model", "[2/3] balance", "[3/3] mesh"]:
        assert stage in err, err
