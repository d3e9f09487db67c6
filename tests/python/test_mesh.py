# SPDX-License-Identifier: Apache-2.0
"""crease.fit and crease.bake give the numbers crease fit and crease bake write."""

import json

import numpy as np
import pytest

import crease
from conftest import bits, read_markers_csv, run_cli


def read_obj(path):
    """An OBJ's v and vt lines as float64 arrays (its numbers read back to the doubles written),
    and its faces' corners."""
    v, vt, counts, corners = [], [], [], []
    for line in open(path, encoding="utf-8"):
        words = line.split()
        if not words:
            continue
        if words[0] == "v":
            v.append([float(w) for w in words[1:4]])
        elif words[0] == "vt":
            vt.append([float(w) for w in words[1:3]])
        elif words[0] == "f":
            counts.append(len(words) - 1)
            corners += [[int(i) - 1 for i in w.split("/")[:2]] for w in words[1:]]
    return np.array(v), np.array(vt), np.array(counts), np.array(corners)


def test_fit_is_the_clis(sample_capture, tmp_path):
    c = sample_capture
    markers = c / "truth/smile_markers.csv"
    run_cli("fit", c / "generic_face.obj", c / "LANDMARKS.json", markers, "--lambda", "0.5",
            "-o", tmp_path / "cli.obj")
    ours = crease.fit(c / "generic_face.obj", c / "LANDMARKS.json", markers, lambda_=0.5,
                      output=tmp_path / "ours.obj")
    assert (tmp_path / "ours.obj").read_bytes() == (tmp_path / "cli.obj").read_bytes()
    v, vt, counts, corners = read_obj(tmp_path / "cli.obj")
    assert np.array_equal(ours["vertices"], v)
    assert np.array_equal(ours["uvs"], vt)
    assert np.array_equal(ours["face_vertex_counts"], counts)
    assert np.array_equal(ours["face_vertex_indices"], corners[:, 0])
    assert np.array_equal(ours["uv_indices"], corners[:, 1])
    assert ours["report"]["unmatched"] == [] and ours["report"]["flipped_triangles"] == 0


def test_fit_puts_the_landmarks_on_their_markers(sample_capture):
    # With lambda 0 every landmark vertex lands on its marker (a dict here), to rounding.
    c = sample_capture
    landmarks = json.loads((c / "LANDMARKS.json").read_text())
    markers = read_markers_csv(c / "truth/frown_markers.csv")
    seen = []
    ours = crease.fit(c / "generic_face.obj", c / "LANDMARKS.json", markers,
                      progress=seen.append)
    moved = ours["vertices"][[landmarks[n] for n in markers]]
    assert np.abs(moved - np.array(list(markers.values()))).max() < 1e-9
    assert ours["report"]["max_landmark_error"] < 1e-9
    assert ours["report"]["landmarks"] == len(markers)
    assert seen[-1] == "fit, lambda 0"


def test_fit_refuses_with_the_clis_words(sample_capture, tmp_path):
    c = sample_capture
    (tmp_path / "few.csv").write_text("name,x,y,z\nnose_tip,0,0,0\nchin_c,0,-50,0\n")
    done = run_cli("fit", c / "generic_face.obj", c / "LANDMARKS.json", tmp_path / "few.csv",
                   "-o", tmp_path / "x.obj", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.fit(c / "generic_face.obj", c / "LANDMARKS.json", tmp_path / "few.csv")
    assert done.stderr.strip() == f"crease: error: {error.value}"
    with pytest.raises(crease.BadInput, match="holds 2D markers"):
        crease.fit(c / "generic_face.obj", c / "LANDMARKS.json", c / "layout_left.csv")
    with pytest.raises(crease.BadInput, match="lambda_"):
        crease.fit(c / "generic_face.obj", c / "LANDMARKS.json", c / "layout_left.csv",
                   lambda_=-1)


def test_bake_is_the_clis_both_ways(sample_capture, tmp_path):
    c = sample_capture
    mesh, camera = c / "truth/neutral.obj", c / "cameras/front.json"
    normals = c / "truth/neutral_front_normals.exr"
    run_cli("bake", mesh, normals, "--camera", camera, "--size", 64, "--padding", 2,
            "--min-facing", "0.3", "-o", tmp_path / "uv.exr")
    seen = []
    uv = crease.bake(mesh, crease.read_vector_image(normals).pixels, camera=camera, size=64,
                     padding=2, min_facing=0.3, progress=seen.append)
    assert np.array_equal(bits(uv), bits(crease.read_vector_image(tmp_path / "uv.exr").pixels))
    assert seen[0] == "depth buffer" and seen[-1] == "padded by 2 texels"
    # A face's normals in tangent space point along +z where seen.
    a = uv[..., 3] > 0.99
    assert a.sum() > 500 and np.median(uv[a][:, 2]) > 0.9
    run_cli("bake", mesh, tmp_path / "uv.exr", "--camera", camera, "--inverse", "-o",
            tmp_path / "back.exr")
    back = crease.bake(mesh, uv, camera=camera, inverse=True)
    assert np.array_equal(bits(back), bits(crease.read_vector_image(tmp_path / "back.exr").pixels))
    assert back.shape == (256, 256, 4)


def test_bake_refuses(sample_capture):
    c = sample_capture
    mesh, camera = c / "truth/neutral.obj", c / "cameras/front.json"
    square = np.zeros((64, 64, 4), np.float32)
    with pytest.raises(crease.BadInput, match="size=N"):
        crease.bake(mesh, square, camera=camera)
    with pytest.raises(crease.BadInput, match="the map must be the camera's image"):
        crease.bake(mesh, square, camera=camera, size=32)
    with pytest.raises(crease.BadInput, match="square"):
        crease.bake(mesh, np.zeros((64, 32, 4), np.float32), camera=camera, inverse=True)
    with pytest.raises(crease.BadInput, match="min_facing"):
        crease.bake(mesh, square, camera=camera, inverse=True, min_facing=2)
    with pytest.raises(crease.BadInput, match="float64"):
        crease.bake(mesh, np.zeros((256, 256, 4)), camera=camera, size=32)
