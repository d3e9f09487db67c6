# SPDX-License-Identifier: Apache-2.0
"""crease.run runs a pipeline graph as crease run does: the same files, skips and errors."""

import json

import numpy as np
import pytest

import crease
from conftest import (assert_python_runs_during, bits, reports_before_interrupt, run_cli,
                      unit_normals)

GRAPH = {"steps": [
    {"name": "applied", "op": "apply",
     "inputs": {"base": "plates/neutral.exr", "diff": "work/detail.####.exr"},
     "outputs": {"output": "out/normals.####.exr"}, "params": {"mode": "rnm", "strength": 0.5}},
    {"name": "detail", "op": "diff",
     "inputs": {"expression": "plates/face.####.exr", "neutral": "plates/neutral.exr"},
     "outputs": {"-o": "work/detail.####.exr"}, "params": {"highpass": 4}},
]}


def shot(folder, height=16, width=24):
    """A neutral and frames 1-3 of an expression, and the two-step graph above."""
    for sub in ("plates", "work", "out"):
        (folder / sub).mkdir(parents=True)
    crease.write_vector_image(folder / "plates/neutral.exr", unit_normals(height, width, seed=1))
    for f in range(1, 4):
        crease.write_vector_image(folder / f"plates/face.{f:04d}.exr",
                                  unit_normals(height, width, seed=10 + f))
    (folder / "graph.json").write_text(json.dumps(GRAPH))
    return folder / "graph.json"


def pixels(path):
    return bits(crease.read_vector_image(path).pixels)


def test_run_makes_the_clis_files(tmp_path):
    cli_graph, our_graph = shot(tmp_path / "cli"), shot(tmp_path / "ours")
    run_cli("run", cli_graph, "--frames", "1-3")
    assert crease.run(our_graph, frames="1-3", quiet=True) is None
    for f in range(1, 4):
        for name in (f"work/detail.{f:04d}.exr", f"out/normals.{f:04d}.exr"):
            assert np.array_equal(pixels(tmp_path / "ours" / name),
                                  pixels(tmp_path / "cli" / name)), name
    # The same as the steps' own commands.
    run_cli("diff", tmp_path / "cli/plates/face.0002.exr", tmp_path / "cli/plates/neutral.exr",
            "--highpass", "4", "-o", tmp_path / "d.exr")
    assert np.array_equal(pixels(tmp_path / "d.exr"),
                          pixels(tmp_path / "ours/work/detail.0002.exr"))


def test_finished_frames_are_skipped_unless_forced(tmp_path):
    graph = shot(tmp_path)
    crease.run(graph, frames=[1, 2], quiet=True)
    out = tmp_path / "out/normals.0001.exr"
    assert not (tmp_path / "out/normals.0003.exr").exists()
    before = out.stat()
    crease.run(graph, frames=[1, 2], quiet=True)
    assert (out.stat().st_ino, out.stat().st_mtime_ns) == (before.st_ino, before.st_mtime_ns)
    crease.run(graph, frames=[1, 2], force=True, quiet=True)
    assert out.stat().st_ino != before.st_ino  # written anew and renamed into place


def test_failures_are_the_clis_errors(tmp_path):
    graph = shot(tmp_path)
    (tmp_path / "plates/face.0002.exr").write_bytes(b"not an image")
    done = run_cli("run", graph, "--frames", "1-3", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.run(graph, frames="1-3", force=True, quiet=True)
    assert done.stderr.strip().splitlines()[-1] == f"crease: error: {error.value}"
    assert str(error.value).endswith("1 of 3 frames unfinished: 2")
    assert (tmp_path / "out/normals.0003.exr").exists()  # the other frames are done
    # A bad graph is refused before any step runs, with the command's words.
    (tmp_path / "bad.json").write_text(json.dumps(
        {"steps": [{"name": "x", "op": "difff", "outputs": {"o": "x.####.exr"}}]}))
    done = run_cli("run", tmp_path / "bad.json", "--frames", "1", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.run(tmp_path / "bad.json", frames="1")
    assert done.stderr.strip() == f"crease: error: {error.value}"
    with pytest.raises(crease.BadInput, match="frame tokens"):
        crease.run(graph)
    with pytest.raises(crease.BadInput, match="--resume skips"):
        crease.run(graph, frames="1", resume=True, force=True)
    with pytest.raises(crease.BadInput, match="frames: expected"):
        crease.run(graph, frames=1.5)
    with pytest.raises(crease.BadInput, match="run: --threads"):
        crease.run(graph, frames="1", threads=-1)


def test_progress_counts_steps_and_can_stop_the_run(tmp_path):
    graph = shot(tmp_path)
    reports = []
    crease.run(graph, frames="1-2", quiet=True, progress=lambda done, total: reports.append(
        (done, total)))
    assert reports == [(1, 4), (2, 4), (3, 4), (4, 4)]

    class Stop(Exception):
        pass

    def stop_at_three(done, total):
        if done == 3:
            raise Stop()

    graph = shot(tmp_path / "stopped")
    with pytest.raises(Stop):
        crease.run(graph, frames="1-3", quiet=True, progress=stop_at_three)
    folder = tmp_path / "stopped"
    # Frame 1's two steps and frame 2's first (detail, which applied reads) are done.
    assert (folder / "out/normals.0001.exr").exists()
    assert (folder / "work/detail.0002.exr").exists()
    assert not (folder / "out/normals.0002.exr").exists()
    assert not (folder / "work/detail.0003.exr").exists()
    kept = (folder / "out/normals.0001.exr").stat().st_ino
    crease.run(graph, frames="1-3", quiet=True)
    assert (folder / "out/normals.0003.exr").exists()
    assert (folder / "out/normals.0001.exr").stat().st_ino == kept  # skipped, not remade


def test_the_gil_is_released_while_running(tmp_path):
    graph = shot(tmp_path, 384, 512)
    assert_python_runs_during(lambda: crease.run(graph, frames="1-3", quiet=True))


def test_ctrl_c_stops_between_steps(tmp_path):
    graph = shot(tmp_path)
    call = f"crease.run({str(graph)!r}, frames='1-3', quiet=True, progress=progress)"
    assert reports_before_interrupt(call) <= 3
    assert not (tmp_path / "out/normals.0003.exr").exists()
