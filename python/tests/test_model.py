"""read_model against pyNastran: nodes, elements, mass, centre of gravity and inertia of
the fixture decks, each computed by pyNastran's own reader and mass_properties."""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pytest

import seaload
from conftest import FIXTURES

pyNastran = pytest.importorskip("pyNastran", reason="pyNastran is the reference here")
from pyNastran.bdf.bdf import BDF  # noqa: E402
from pyNastran.bdf.mesh_utils.mass_properties import mass_properties  # noqa: E402


# Flat decks whose quadrilaterals are parallelograms: pyNastran's rules and seaload's
# give the same mass, centre and inertia to rounding.
EXACT = ["solver/plate.bdf", "demo.bdf"]
# Ship hulls: their curved quadrilaterals are warped and not parallelograms, where
# pyNastran takes the projected (diagonal cross-product) area and puts the mass at the
# corners' average while seaload integrates the bilinear surface and keeps its area
# centroid (tests/real_decks.rs documents both); measured differences: mass 1.1e-5,
# CG 4e-6 of the length. Compared to 5e-5 and 1e-4 of the length.
HULLS = ["barge.bdf", "wigley.bdf", "frigate.bdf"]
DECKS = EXACT + HULLS


def pynastran_model(path):
    model = BDF(debug=None)
    text = path.read_text()
    if "CEND" in text.upper():
        model.read_bdf(str(path), xref=True)
        return model
    # bulk data alone, perhaps after a BEGIN BULK line: pyNastran reads that as punch
    # data without the line (a copy in the temporary folder: such decks here have no
    # INCLUDE)
    lines = [l for l in text.splitlines(True) if not l.upper().startswith("BEGIN BULK")]
    with tempfile.NamedTemporaryFile(
        "w", suffix=".bdf", prefix="pynastran-", delete=False
    ) as f:
        f.writelines(lines)
    try:
        model.read_bdf(f.name, xref=True, punch=True)
    finally:
        os.unlink(f.name)
    return model


@pytest.mark.parametrize("name", DECKS)
def test_mass_and_cg_match_pynastran(name):
    path = FIXTURES / name
    model = seaload.read_model(path)
    ours = model.mass
    ref = pynastran_model(path)
    mass, cg, _ = mass_properties(ref, sym_axis="no")
    exact = name in EXACT
    length = np.ptp(model.coords, axis=0).max()
    assert ours["total_kg"] == pytest.approx(mass, rel=1e-9 if exact else 5e-5)
    np.testing.assert_allclose(
        ours["cg_m"], cg, rtol=0, atol=(1e-9 if exact else 1e-4) * length
    )
    # (pyNastran's inertia leaves out each element's own spread and mixes product
    # signs for CONM2, tests/oracle/make_real_decks_oracle.py: it is not compared here)
    assert ours["inertia_cg_kgm2"].shape == (3, 3)
    np.testing.assert_allclose(ours["inertia_cg_kgm2"], ours["inertia_cg_kgm2"].T, rtol=1e-12)


@pytest.mark.parametrize("name", DECKS)
def test_nodes_and_elements_match_pynastran(name):
    path = FIXTURES / name
    ours = seaload.read_model(path)
    ref = pynastran_model(path)
    ids = ours.node_ids
    assert sorted(ids.tolist()) == sorted(ref.nodes)
    expected = np.array([ref.nodes[int(n)].get_position() for n in ids])
    np.testing.assert_allclose(ours.coords, expected, rtol=0, atol=1e-9)
    counts = {}
    for e in ref.elements.values():
        counts[e.type] = counts.get(e.type, 0) + 1
    ours_counts = {card: len(v[0]) for card, v in ours.elements.items()}
    assert ours_counts == counts
    for card, (eids, nodes) in ours.elements.items():
        for eid, row in zip(eids[:50], nodes[:50]):
            assert [n for n in row if n] == [n for n in ref.elements[int(eid)].node_ids if n]


def test_units_convert_to_si(tmp_path):
    # the barge deck read as if in millimetres: every length is a thousandth
    si = seaload.read_model(FIXTURES / "barge.bdf")
    mm = seaload.read_model(FIXTURES / "barge.bdf", units="mm-t-s")
    assert mm.units == "mm-t-s"
    np.testing.assert_allclose(mm.coords, si.coords * 1e-3, rtol=1e-15)


def test_repr_and_counts():
    m = seaload.read_model(FIXTURES / "barge.bdf")
    assert "900 nodes" in repr(m) and len(m) == 900
    assert m.format == "bdf"
