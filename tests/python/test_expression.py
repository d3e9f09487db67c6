# SPDX-License-Identifier: Apache-2.0
"""crease.ExpressionSpace: the weights crease solve writes, the KKT conditions of the QP, and
the temporal term over a sequence."""

import json

import numpy as np
import pytest

import crease
from conftest import MARKERS, run_cli, write_markers


def markers_of(path):
    rows = [line.split(",") for line in path.read_text().splitlines()[1:]]
    return {r[0]: [float(v) for v in r[1:]] for r in rows}


@pytest.mark.parametrize("examples, similarity", [("EXAMPLES.json", False),
                                                  ("REGIONS.json", False),
                                                  ("REGIONS.json", True)])
def test_solve_is_the_clis(space, tmp_path, examples, similarity):
    frame = space / "smile.csv"
    args = ["solve", space / examples, frame, "-o", tmp_path / "w.json"]
    run_cli(*args, *(["--similarity"] if similarity else []))
    cli = json.loads((tmp_path / "w.json").read_text())
    s = crease.ExpressionSpace(space / examples, similarity=similarity)
    assert s.solve(frame).to_dict() == cli
    # the same markers as a dict and as an array in marker_names' order
    as_dict = markers_of(frame)
    assert s.solve(as_dict).to_dict() == cli
    array = np.array([as_dict[name] for name in s.marker_names])
    assert s.solve(array).to_dict() == cli


def test_the_weights_meet_the_kkt_conditions(space, tmp_path):
    # No rigid markers in EXAMPLES.json, so the QP's matrix is the examples' coordinates as they
    # are: A = [G_neutral, G_smile, ...], one column per weight, x0 y0 z0 x1 ... down each.
    s = crease.ExpressionSpace(space / "EXAMPLES.json")
    columns = [markers_of(space / f"{name}.csv") for name in ["neutral", "smile", "frown",
                                                                "brow_raise"]]
    a = np.array([[c[m][k] for c in columns] for m in s.marker_names for k in range(3)])
    rng = np.random.default_rng(5)
    for trial in range(20):
        g_dict = {m: list(np.array(columns[0][m]) + rng.normal(scale=5, size=3))
                  for m in s.marker_names}
        g = np.array([g_dict[m][k] for m in s.marker_names for k in range(3)])
        w = s.solve(g_dict)
        c, mu, nu = w.values, w.sum_multiplier, w.bound_multipliers
        assert abs(c.sum() - 1) < 1e-12 and np.all(c >= -1e-12)  # zero within rounding
        assert np.all(nu >= -1e-9) and np.allclose(nu * c, 0, atol=1e-9)
        stationarity = a.T @ (a @ c - g) + mu - nu
        assert np.allclose(stationarity, 0, atol=1e-6 * np.abs(a.T @ g).max()), stationarity
        assert w.residual == pytest.approx(np.linalg.norm(a @ c - g), rel=1e-9)


def test_a_sequence_is_the_clis(space, tmp_path):
    rng = np.random.default_rng(9)
    smile = np.array([markers_of(space / "smile.csv")[m] for m in MARKERS])
    frown = np.array([markers_of(space / "frown.csv")[m] for m in MARKERS])
    frames = []
    for f in range(1, 7):
        t = (f - 1) / 5
        path = write_markers(tmp_path / f"m.{f:04d}.csv",
                             (1 - t) * smile + t * frown + rng.normal(scale=0.5, size=smile.shape))
        frames.append(path)
    run_cli("solve", space / "REGIONS.json", tmp_path / "m.####.csv", "-o", tmp_path / "w.####.json",
            "--frames", "1-6", "--lambda", "0.3")
    s = crease.ExpressionSpace(space / "REGIONS.json")
    solved = s.solve_sequence(frames, lambda_=0.3)
    for f, w in enumerate(solved, start=1):
        assert w.to_dict() == json.loads((tmp_path / f"w.{f:04d}.json").read_text())
    # frame by frame with previous= is the same chain
    previous = None
    for path, w in zip(frames, solved):
        previous = s.solve(path, lambda_=0.3, previous=previous) if previous else s.solve(path)
        assert previous.to_dict() == w.to_dict()
    # the temporal term trades residual for less flicker
    free = s.solve_sequence(frames)
    flicker = lambda ws: sum(np.abs(a.values - b.values).sum() for a, b in zip(ws, ws[1:]))
    assert flicker(solved) < flicker(free)


def test_bad_markers_are_bad_input(space):
    s = crease.ExpressionSpace(space / "EXAMPLES.json")
    with pytest.raises(crease.BadInput, match="chin"):
        s.solve({m: [0.0, 0.0, 0.0] for m in MARKERS if m != "chin"})
    with pytest.raises(crease.BadInput, match=r"shape \(9, 3\)"):
        s.solve(np.zeros((8, 3)))
    with pytest.raises(crease.BadInput, match="finite"):
        s.solve({m: [0.0, float("nan"), 0.0] for m in MARKERS})
    with pytest.raises(crease.BadInput, match="previous"):
        s.solve(space / "smile.csv", lambda_=0.5)
    with pytest.raises(crease.BadInput, match="lambda"):
        s.solve_sequence([space / "smile.csv"], lambda_=-1)
    with pytest.raises(crease.BadInput, match="EXAMPLES.json"):
        crease.ExpressionSpace(space / "missing" / "EXAMPLES.json")
