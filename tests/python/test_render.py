# SPDX-License-Identifier: Apache-2.0
"""crease.render gives the bits crease render writes, releases the GIL, reports progress and
stops on Ctrl-C."""

import numpy as np
import pytest

import crease
from conftest import (assert_python_runs_during, bits, reports_before_interrupt, run_cli,
                      write_scene)

GROUPS = {"beauty": "R,G,B,A", "albedo": "albedo.R,albedo.G,albedo.B", "N": "N.x,N.y,N.z",
          "Z": "Z", "diffuse": "diffuse.R,diffuse.G,diffuse.B",
          "specular": "specular.R,specular.G,specular.B"}


@pytest.mark.parametrize("preview", [False, True])
def test_render_is_the_clis(tmp_path, preview):
    path, scene = write_scene(tmp_path)
    run_cli("render", path, "-o", tmp_path / "r.exr", "--spp", 3,
            *(["--preview"] if preview else []))
    ours = crease.render(path, spp=3, preview=preview)
    for name, channels in GROUPS.items():
        cli = crease.read_image(tmp_path / "r.exr", channels=channels).pixels
        assert np.array_equal(bits(ours[name]), bits(cli)), name
    for light in ["key", "fill"]:
        cli = crease.read_image(tmp_path / "r.exr", channels=f"{light}.R,{light}.G,{light}.B")
        assert np.array_equal(bits(ours["lights"][light]), bits(cli.pixels)), light
    # A dict holding the same scene renders the same bits.
    again = crease.render(scene, spp=3, preview=preview, folder=tmp_path)
    assert np.array_equal(bits(again["beauty"]), bits(ours["beauty"]))
    assert ours["beauty"].shape == (32, 48, 4)
    # views of one interleaved image: their bytes interleave, and a pixel spans every channel
    assert np.may_share_memory(ours["beauty"], ours["N"])
    assert ours["N"].strides[1] == ours["beauty"].strides[1] == 4 * (4 + 3 * 4 + 1 + 3 * 2)


def test_aovs_are_chosen_by_name(tmp_path):
    path, _ = write_scene(tmp_path)
    r = crease.render(path, spp=1, aovs=["Z"], preview=True)
    assert sorted(r) == ["Z", "beauty"]
    with pytest.raises(crease.BadInput, match="aovs: .*bogus"):
        crease.render(path, spp=1, aovs=["bogus"])


def test_progress_is_called_after_each_pass_and_may_stop_it(tmp_path):
    path, _ = write_scene(tmp_path)
    calls = []
    crease.render(path, spp=5, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(i, 5) for i in range(1, 6)]

    class Stop(Exception):
        pass

    def stop(done, total):
        if done == 2:
            raise Stop()
    with pytest.raises(Stop):
        crease.render(path, spp=5, progress=stop)


def test_the_gil_is_released_while_rendering(tmp_path):
    path, _ = write_scene(tmp_path, width=160, height=120)
    assert_python_runs_during(lambda: crease.render(path, spp=64))


def test_ctrl_c_stops_a_render_between_passes(tmp_path):
    path, _ = write_scene(tmp_path, width=160, height=120)
    call = f"crease.render({str(path)!r}, spp=1000, progress=progress)"
    assert reports_before_interrupt(call) <= 3


def test_bad_scenes_are_bad_input(tmp_path):
    path, scene = write_scene(tmp_path)
    with pytest.raises(crease.BadInput, match="spp"):
        crease.render(path, spp=0)
    with pytest.raises(crease.BadInput, match="scene: .*colour"):
        crease.render({**scene, "colour": 1}, folder=tmp_path)
    with pytest.raises(crease.BadInput, match="missing.json"):
        crease.render(tmp_path / "missing.json")
    with pytest.raises(crease.BadInput, match="bumps.obj"):
        crease.render(scene, folder=tmp_path / "elsewhere")
