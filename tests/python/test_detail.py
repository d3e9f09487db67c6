# SPDX-License-Identifier: Apache-2.0
"""crease.diff, apply and blend give the bits crease diff, apply and blend write."""

import json

import numpy as np
import pytest

import crease
from conftest import bits, run_cli, unit_normals


@pytest.fixture
def maps(tmp_path):
    e, n = unit_normals(40, 56, 11, invalid=30), unit_normals(40, 56, 12, invalid=30)
    e[3, 4, 0] = np.nan  # non-finite: invalid in both front ends
    crease.write_vector_image(tmp_path / "e.exr", e)
    crease.write_vector_image(tmp_path / "n.exr", n)
    y, x = np.mgrid[0:40, 0:56]
    crease.write_image(tmp_path / "m.exr", (0.5 + 0.5 * np.sin(x / 7.0) * np.cos(y / 5.0))
                       .astype(np.float32)[..., None])
    return tmp_path


@pytest.mark.parametrize("highpass", [0, 6])
def test_diff_is_the_clis(maps, highpass):
    run_cli("diff", maps / "e.exr", maps / "n.exr", "--mask", maps / "m.exr", "--highpass",
            highpass, "-o", maps / "d.exr")
    cli = crease.read_vector_image(maps / "d.exr").pixels
    e = crease.read_vector_image(maps / "e.exr").pixels
    n = crease.read_vector_image(maps / "n.exr").pixels
    m = crease.read_image(maps / "m.exr").pixels
    assert np.array_equal(bits(crease.diff(e, n, mask=m, highpass=highpass)), bits(cli))


def test_diff_is_the_difference():
    e, n = unit_normals(6, 5, 1), unit_normals(6, 5, 2)
    d = crease.diff(e, n)
    assert np.array_equal(d[..., :3], e[..., :3] - n[..., :3])
    assert np.all(d[..., 3] == 1)


@pytest.mark.parametrize("mode, strength, neutral", [("add", 1.0, False), ("add", 0.35, False),
                                                      ("rnm", 0.8, False), ("rnm", 1.0, True)])
def test_apply_is_the_clis(maps, mode, strength, neutral):
    run_cli("diff", maps / "e.exr", maps / "n.exr", "-o", maps / "d.exr")
    args = ["apply", maps / "n.exr", maps / "d.exr", "--mode", mode, "--strength", strength,
            "-o", maps / "a.exr"]
    if neutral:
        args += ["--neutral", maps / "e.exr"]
    run_cli(*args)
    cli = crease.read_vector_image(maps / "a.exr").pixels
    base = crease.read_vector_image(maps / "n.exr").pixels
    d = crease.read_vector_image(maps / "d.exr").pixels
    ours = crease.apply(base, d, mode=mode, strength=strength,
                        neutral=crease.read_vector_image(maps / "e.exr").pixels if neutral else None)
    assert np.array_equal(bits(ours), bits(cli))


def test_apply_undoes_diff():
    e, n = unit_normals(8, 8, 3), unit_normals(8, 8, 4)
    back = crease.apply(n, crease.diff(e, n))
    assert np.allclose(back[..., :3], e[..., :3], atol=2e-6)


def test_apply_refuses_what_means_nothing():
    n = unit_normals(4, 4, 1)
    with pytest.raises(crease.BadInput, match="mode"):
        crease.apply(n, n, mode="screen")
    with pytest.raises(crease.BadInput, match='used by mode "rnm" only'):
        crease.apply(n, n, neutral=n)


def test_blend_with_weights_is_the_clis(space, tmp_path):
    weights = {"weights": {"neutral": 0.1, "smile": 0.5, "frown": 0.15, "brow_raise": 0.25}}
    (tmp_path / "w.json").write_text(json.dumps(weights))
    run_cli("blend", space / "EXAMPLES.json", "--weights", tmp_path / "w.json", "-o",
            tmp_path / "b.exr")
    cli = crease.read_vector_image(tmp_path / "b.exr").pixels
    assert np.array_equal(bits(crease.blend(space / "EXAMPLES.json", weights=weights)), bits(cli))
    assert np.array_equal(bits(crease.blend(space / "EXAMPLES.json", weights=tmp_path / "w.json")),
                          bits(cli))
    # Σ c_i D_i, by hand, where every map is valid
    expected = sum(w * crease.read_vector_image(space / f"{name}.exr").pixels[..., :3]
                   for name, w in weights["weights"].items() if name != "neutral")
    assert np.allclose(cli[..., :3], expected, atol=1e-6)


def test_blend_with_markers_is_the_clis(space, tmp_path):
    run_cli("blend", space / "REGIONS.json", "--markers", space / "frown.csv", "-o",
            tmp_path / "b.exr")
    cli = crease.read_vector_image(tmp_path / "b.exr").pixels
    ours = crease.blend(space / "REGIONS.json", markers=space / "frown.csv")
    assert np.array_equal(bits(ours), bits(cli))


def test_blend_refuses_weights_that_do_not_sum_to_one(space):
    with pytest.raises(crease.BadInput, match="weights"):
        crease.blend(space / "EXAMPLES.json", weights={"weights": {"smile": 0.5}})
    b = crease.blend(space / "EXAMPLES.json", weights={"weights": {"smile": 0.5}}, normalize=True)
    smile = crease.read_vector_image(space / "smile.exr").pixels
    assert np.allclose(b[..., :3], smile[..., :3], atol=1e-7)
    with pytest.raises(crease.BadInput, match="give the weights"):
        crease.blend(space / "EXAMPLES.json")
