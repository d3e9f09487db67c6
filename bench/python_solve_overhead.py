# SPDX-License-Identifier: Apache-2.0
"""The per-call cost of crease.ExpressionSpace.solve against the C++ QP's own time, in one run.

    PYTHONPATH=build/python python3 bench/python_solve_overhead.py build/bench/bench_qp

Builds an expression space of the size bench_qp solves (30 examples of 60 3D markers, no rigid
markers: the solve is the QP and the marker lookup), times solve() on frames near a mix of
three examples, given as an array in marker_names' order (the quickest form) and as a dict, then
runs bench_qp's BM_SimplexQpSolve/target:0 (the same kind of frames) for the C++ QP alone and prints the ratios. The goal: an
array call within 2x the QP's time plus the marker copy (numpy's copy of the (60, 3) array)."""

import json
import subprocess
import sys
import tempfile
import timeit
from pathlib import Path

import numpy as np

import crease

EXAMPLES, MARKERS = 30, 60


def write_space(folder: Path):
    rng = np.random.default_rng(2024)
    names = [f"m{i:02d}" for i in range(MARKERS)]
    neutral = rng.normal(scale=10, size=(MARKERS, 3))
    detail = np.zeros((4, 4, 4), np.float32)
    detail[..., 3] = 1
    crease.write_vector_image(folder / "d.exr", detail)

    def write(path, positions):
        with open(path, "w", encoding="utf-8") as f:
            f.write("name,x,y,z\n")
            for n, p in zip(names, positions):
                f.write(f"{n},{p[0]!r},{p[1]!r},{p[2]!r}\n")

    write(folder / "neutral.csv", neutral)
    examples, positions = [], [neutral]
    for i in range(EXAMPLES - 1):  # the neutral is the 30th weight
        moved = neutral + rng.normal(scale=0.5, size=neutral.shape)
        write(folder / f"e{i}.csv", moved)
        positions.append(moved)
        examples.append({"name": f"e{i}", "markers": f"e{i}.csv", "detail": "d.exr"})
    (folder / "EXAMPLES.json").write_text(
        json.dumps({"neutral": {"markers": "neutral.csv"}, "examples": examples}))
    frames = []
    for _ in range(64):
        c = np.zeros(EXAMPLES)
        c[rng.integers(0, EXAMPLES, size=3)] += rng.exponential(size=3)
        c /= c.sum()
        frames.append(sum(w * p for w, p in zip(c, positions)) +
                      rng.normal(scale=0.02, size=neutral.shape))
    return names, frames


def per_call(fn, calls):
    """The median over 7 repeats of the mean time per call, in microseconds."""
    times = timeit.repeat(fn, number=calls, repeat=7)
    return 1e6 * float(np.median(times)) / calls


def main():
    bench_qp = sys.argv[1] if len(sys.argv) > 1 else "build/bench/bench_qp"
    with tempfile.TemporaryDirectory() as tmp:
        names, frames = write_space(Path(tmp))
        space = crease.ExpressionSpace(Path(tmp) / "EXAMPLES.json")
        assert space.marker_names == names
        dicts = [dict(zip(names, f.tolist())) for f in frames]
        k = iter(range(10**9))
        array_us = per_call(lambda: space.solve(frames[next(k) % 64]), 20000)
        dict_us = per_call(lambda: space.solve(dicts[next(k) % 64]), 5000)
        copy_us = per_call(lambda: frames[next(k) % 64].copy(), 20000)
    done = subprocess.run([bench_qp, "--benchmark_filter=BM_SimplexQpSolve/target:0/",
                           "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                          capture_output=True, text=True, check=True)
    rows = json.loads(done.stdout)["benchmarks"]
    qp_us = next(r["real_time"] for r in rows if r.get("aggregate_name") == "median")
    unit = next(r["time_unit"] for r in rows if r.get("aggregate_name") == "median")
    qp_us *= {"ns": 1e-3, "us": 1.0, "ms": 1e3}[unit]
    budget = 2 * qp_us + copy_us
    print(f"C++ QP alone (bench_qp, its median):  {qp_us:.2f} us")
    print(f"numpy copy of the (60, 3) markers:     {copy_us:.2f} us")
    print(f"crease solve, markers as an array:     {array_us:.2f} us "
          f"({array_us / qp_us:.2f}x the QP; goal <= 2x + the copy = {budget:.2f} us)")
    print(f"crease solve, markers as a dict:       {dict_us:.2f} us ({dict_us / qp_us:.2f}x)")
    return 0 if array_us <= budget else 1


if __name__ == "__main__":
    sys.exit(main())
