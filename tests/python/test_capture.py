# SPDX-License-Identifier: Apache-2.0
"""crease.detect_markers and crease.triangulate give the numbers crease markers detect and crease
triangulate write, near the sample capture's true markers."""

import json

import numpy as np
import pytest

import crease
from conftest import read_markers_csv, run_cli

COLOUR = (0.05, 0.36, 0.07)  # the sample's marker colour (CAPTURE.json)
OPTIONS = {"color": COLOUR, "threshold": 0.3, "min_roundness": 0.2, "gate": 0.5, "min_area": 2}
FLAGS = ["--color", ",".join(map(str, COLOUR)), "--threshold", "0.3", "--min-roundness", "0.2",
         "--gate", "0.5", "--min-area", "2"]


def camera(path):
    c = json.loads(path.read_text())
    return np.array(c["K"]), np.array(c["R"]), np.array(c["t"])


def project(cam, points):
    K, R, t = cam
    p = (K @ (R @ points.T + t[:, None])).T
    return p[:, :2] / p[:, 2:]


def test_detect_markers_is_the_clis(sample_capture, tmp_path):
    c = sample_capture
    truth = read_markers_csv(c / "truth/neutral_markers.csv")
    for view in ("left", "right"):
        photo, layout = c / f"photos/neutral_{view}.exr", c / f"layout_{view}.csv"
        done = run_cli("markers", "detect", photo, "--layout", layout, *FLAGS, "-o",
                       tmp_path / f"{view}.csv")
        ours = crease.detect_markers(photo, layout=layout, **OPTIONS)
        assert ours["markers"] == read_markers_csv(tmp_path / f"{view}.csv")
        assert list(ours["markers"]) == ours["names"]
        assert np.array_equal(ours["positions"], np.array(list(ours["markers"].values())))
        assert f"(fit RMS {ours['rms_px']:.3f} px), {ours['extra']} extra" in done.stderr
        layout_names = list(read_markers_csv(layout))
        assert sorted(ours["names"] + ours["not_found"]) == sorted(layout_names)
        assert len(ours["names"]) >= 40
        # Near where the camera sees the true markers (dots on a curved face: their centroid).
        seen = project(camera(c / f"cameras/{view}.json"),
                       np.array([truth[n] for n in ours["names"]]))
        error = np.linalg.norm(ours["positions"] - seen, axis=1)
        assert np.median(error) < 0.5, np.median(error)
    # A layout given as a dict is the file's.
    as_dict = crease.detect_markers(c / "photos/neutral_left.exr",
                                    layout=read_markers_csv(c / "layout_left.csv"), **OPTIONS)
    assert as_dict["markers"] == crease.detect_markers(
        c / "photos/neutral_left.exr", layout=c / "layout_left.csv", **OPTIONS)["markers"]


def test_a_list_of_photos_is_tracked_as_frames_are(sample_capture, tmp_path):
    c = sample_capture
    frames = ["neutral", "smile", "frown"]
    for i, e in enumerate(frames):
        (tmp_path / f"photo.{i + 1:04d}.exr").symlink_to(c / f"photos/{e}_left.exr")
    run_cli("markers", "detect", tmp_path / "photo.####.exr", "--layout", c / "layout_left.csv",
            *FLAGS, "--frames", "1-3", "-o", tmp_path / "m.####.csv")
    seen = []
    ours = crease.detect_markers([tmp_path / f"photo.{i:04d}.exr" for i in (1, 2, 3)],
                                 layout=c / "layout_left.csv", progress=seen.append, **OPTIONS)
    assert len(ours) == 3 and len(seen) == 3
    for i, r in enumerate(ours):
        assert r["markers"] == read_markers_csv(tmp_path / f"m.{i + 1:04d}.csv")


def test_detect_markers_refuses_with_the_clis_words(sample_capture, tmp_path):
    c = sample_capture
    photo = c / "photos/neutral_left.exr"
    done = run_cli("markers", "detect", photo, "--layout", c / "layout_left.csv", "--color",
                   "1,0,1", "-o", tmp_path / "m.csv", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.detect_markers(photo, layout=c / "layout_left.csv", color=(1, 0, 1))
    assert done.stderr.strip() == f"crease: error: {error.value}"
    with pytest.raises(crease.BadInput, match="gate"):
        crease.detect_markers(photo, layout=c / "layout_left.csv", gate=0.6)
    with pytest.raises(crease.BadInput, match="min_area"):
        crease.detect_markers(photo, layout=c / "layout_left.csv", min_area=0)
    with pytest.raises(crease.BadInput, match="missing.csv"):
        crease.detect_markers(photo, layout=c / "missing.csv")


def test_triangulate_is_the_clis(sample_capture, tmp_path):
    c = sample_capture
    paths = {}
    for view in ("left", "right"):
        paths[view] = tmp_path / f"{view}.csv"
        run_cli("markers", "detect", c / f"photos/neutral_{view}.exr", "--layout",
                c / f"layout_{view}.csv", *FLAGS, "-o", paths[view])
    run_cli("triangulate", paths["left"], paths["right"], "--cameras", c / "cameras/CAMS.json",
            "-o", tmp_path / "m3.csv", "--report", tmp_path / "report.json")
    ours = crease.triangulate(paths["left"], paths["right"], cameras=c / "cameras/CAMS.json")
    assert ours["markers"] == read_markers_csv(tmp_path / "m3.csv")
    assert ours["report"] == json.loads((tmp_path / "report.json").read_text())
    assert ours["positions"].shape == (len(ours["names"]), 3)
    # Dicts and the two camera files give the same.
    again = crease.triangulate(read_markers_csv(paths["left"]), read_markers_csv(paths["right"]),
                               cameras=(c / "cameras/left.json", c / "cameras/right.json"))
    assert again["markers"] == ours["markers"] and again["report"] == ours["report"]
    # Near the true markers (mm), reprojecting within a pixel or so.
    truth = read_markers_csv(c / "truth/neutral_markers.csv")
    error = [np.linalg.norm(np.subtract(p, truth[n])) for n, p in ours["markers"].items()]
    assert np.median(error) < 1.0, np.median(error)
    assert ours["report"]["rms_px"] < 1.0
    assert {m["name"] for m in ours["report"]["markers"]} == set(ours["names"])


def test_triangulate_refuses_with_the_clis_words(sample_capture, tmp_path):
    c = sample_capture
    m3 = c / "truth/neutral_markers.csv"
    done = run_cli("triangulate", m3, m3, "--cameras", c / "cameras/CAMS.json", "-o",
                   tmp_path / "x.csv", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.triangulate(m3, m3, cameras=c / "cameras/CAMS.json")
    assert done.stderr.strip() == f"crease: error: {error.value}"
    (tmp_path / "a.csv").write_text("name,x,y\na,10,10\n")
    (tmp_path / "b.csv").write_text("name,x,y\nb,10,10\n")
    done = run_cli("triangulate", tmp_path / "a.csv", tmp_path / "b.csv", "--cameras",
                   c / "cameras/CAMS.json", "-o", tmp_path / "x.csv", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.triangulate(tmp_path / "a.csv", tmp_path / "b.csv",
                           cameras=c / "cameras/CAMS.json")
    assert done.stderr.strip().splitlines()[-1] == f"crease: error: {error.value}"
    with pytest.raises(crease.BadInput, match="cameras: expected"):
        crease.triangulate(tmp_path / "a.csv", tmp_path / "b.csv", cameras=[1])
