# SPDX-License-Identifier: Apache-2.0
"""crease.read_image and write_image: the project's own reading and writing, round trips, and
the same bits as the crease program reads."""

import numpy as np
import pytest

import crease
from conftest import bits, run_cli, unit_normals


def test_a_written_image_reads_back_with_its_header(tmp_path):
    rng = np.random.default_rng(3)
    pixels = rng.normal(size=(13, 21, 3)).astype(np.float32)
    path = tmp_path / "plate.exr"
    matrix = [float(i) for i in range(16)]
    crease.write_image(path, pixels, colorspace="ACEScg",
                       metadata={"shot": "sq010_0040", "take": 3, "exposure": 0.5,
                                 "worldToCamera": matrix, "tags": ["a", "b"]})
    f = crease.read_image(path)
    assert np.array_equal(bits(f.pixels), bits(pixels))
    assert f.channels == ["R", "G", "B"]
    assert f.channel_types == ["float"] * 3
    assert f.colorspace == "ACEScg"
    assert f.data_window == (0, 0, 21, 13) and f.display_window == (0, 0, 21, 13)
    assert f.format == "openexr"
    m = f.metadata
    assert m["shot"] == "sq010_0040" and m["take"] == 3 and m["exposure"] == 0.5
    assert m["worldToCamera"] == matrix
    assert m["tags"] == ["a", "b"]
    assert m["Software"].startswith("Crease ")


def test_like_carries_windows_and_metadata(tmp_path):
    pixels = unit_normals(6, 9, 2)
    crease.write_image(tmp_path / "a.exr", pixels, channels=["N.x", "N.y", "N.z", "A"],
                       metadata={"studio:department": "lookdev"})
    a = crease.read_image(tmp_path / "a.exr")
    crease.write_image(tmp_path / "b.exr", a.pixels * 2, a, type="half", compression="piz")
    b = crease.read_image(tmp_path / "b.exr")
    assert b.channels == a.channels  # in the file's order (EXR sorts them by name)
    assert sorted(b.channels) == ["A", "N.x", "N.y", "N.z"]
    assert b.channel_types == ["half"] * 4
    assert b.metadata["studio:department"] == "lookdev" and b.metadata["compression"] == "piz"
    assert np.array_equal(b.pixels, (a.pixels * 2).astype(np.float16).astype(np.float32))
    with pytest.raises(crease.BadInput, match=r"the pixels are 3×6, the file .* holds 9×6"):
        crease.write_image(tmp_path / "c.exr", a.pixels[:, :3], a)


def test_channels_and_layers_are_chosen_as_the_cli_chooses_them(tmp_path):
    pixels = np.arange(4 * 5 * 6, dtype=np.float32).reshape(4, 5, 6)
    path = tmp_path / "layers.exr"
    crease.write_image(path, pixels, channels=["R", "G", "B", "N.x", "N.y", "N.z"])
    n = crease.read_image(path, channels="N")
    assert n.channels == ["N.x", "N.y", "N.z"]
    assert np.array_equal(n.pixels, pixels[..., 3:])
    v = crease.read_vector_image(path, channels="N")
    assert np.array_equal(v.pixels[..., :3], pixels[..., 3:]) and np.all(v.pixels[..., 3] == 1)
    with pytest.raises(crease.BadInput, match="layers.exr"):
        crease.read_image(path, channels="P")


def test_a_cli_output_reads_as_the_cli_reads_it(tmp_path):
    # crease convert writes half; reading it back here gives what the CLI's next step would get.
    crease.write_image(tmp_path / "in.exr", unit_normals(7, 5, 4))
    run_cli("convert", tmp_path / "in.exr", "-o", tmp_path / "half.exr", "--half")
    f = crease.read_image(tmp_path / "half.exr")
    assert f.channel_types == ["half"] * 4
    source = crease.read_image(tmp_path / "in.exr").pixels
    assert np.array_equal(f.pixels, source.astype(np.float16).astype(np.float32))


def test_bad_files_and_values_are_bad_input(tmp_path):
    with pytest.raises(crease.BadInput, match="missing.exr"):
        crease.read_image(tmp_path / "missing.exr")
    (tmp_path / "junk.exr").write_bytes(b"not an image")
    with pytest.raises(crease.BadInput, match="junk.exr"):
        crease.read_image(tmp_path / "junk.exr")
    px = np.zeros((2, 2, 3), np.float32)
    with pytest.raises(crease.BadInput, match="metadata\\[bad\\]"):
        crease.write_image(tmp_path / "m.exr", px, metadata={"bad": {"nested": 1}})
    with pytest.raises(crease.BadInput, match="unknown pixel type"):
        crease.write_image(tmp_path / "t.exr", px, type="double")
    with pytest.raises(crease.BadInput, match="5 channels have no conventional names"):
        crease.write_image(tmp_path / "c.exr", np.zeros((2, 2, 5), np.float32))
    assert not any(tmp_path.glob("[mtc].exr"))  # nothing half-written is left
    assert not any(p.name.startswith(".crease-tmp") for p in tmp_path.iterdir())


def test_the_error_message_is_the_clis(tmp_path):
    missing = tmp_path / "missing.exr"
    crease.write_vector_image(tmp_path / "n.exr", unit_normals(3, 3, 1))
    done = run_cli("diff", missing, tmp_path / "n.exr", "-o", tmp_path / "d.exr", expect=2)
    with pytest.raises(crease.BadInput) as caught:
        crease.read_vector_image(missing)
    assert f"crease: error: {caught.value}" in done.stderr
