"""The benchmarks measure what they say: the peer problem is the exact plane wave, the fits fit."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import bench_peers
from benchmarks.bench import scaling_exponent
from simcontact.state import V1, V2


def test_peer_problem_starts_on_the_exact_wave_and_comes_back_after_one_period():
    n = 32
    dt, steps, period = bench_peers._steps(n)
    assert dt * steps == pytest.approx(period) and dt <= bench_peers.CFL / n / bench_peers._material().c1 * (1 + 1e-12)
    q0, q1 = bench_peers._exact(n, 0.0), bench_peers._exact(n, period)
    assert np.allclose(q0, q1, atol=1e-9 * np.abs(q0).max())  # periodic in time
    assert np.abs(q0[V1]).max() == pytest.approx(bench_peers.AMPLITUDE / np.sqrt(2), rel=0.02)


@pytest.mark.parametrize("order,bound", [(1, 0.6), (2, 0.1)])
def test_simcontact_side_of_the_peer_benchmark_converges(order, bound):
    coarse = bench_peers.run_simcontact(24, order)["error"]
    fine = bench_peers.run_simcontact(48, order)["error"]
    assert fine < bound
    assert coarse / fine > (1.7 if order == 1 else 3.0)  # first / second order under refinement


def test_l1_error_is_relative_and_zero_on_the_exact_state():
    ex = bench_peers._exact(16, 0.0)
    assert bench_peers.l1_velocity_error(ex[V1], ex[V2], ex) == 0.0
    assert bench_peers.l1_velocity_error(2 * ex[V1], 2 * ex[V2], ex) == pytest.approx(1.0)


def test_scaling_exponent_of_a_power_law():
    cells = [200**2, 400**2, 800**2]
    assert scaling_exponent(cells, [3e-9 * c**1.1 for c in cells]) == pytest.approx(1.1)


def test_contact_benchmark_times_the_die_point_solver_on_the_same_problems():
    from benchmarks.bench_problem import bench_contact_solver

    c = bench_contact_solver(n=300)
    assert c["die_point_max_difference"] < 1e-12
    assert c["die_point_inner_mean"] == pytest.approx(c["friction_inner_mean"])
    assert c["die_point_outer_mean"] == pytest.approx(c["friction_outer_mean"])


def test_akantu_mesh_is_the_simcontact_grid_with_the_block_nodes_first(tmp_path):
    """The Akantu side's Gmsh mesh (benchmarks/bench_akantu.py, written without akantu): the
    block is simcontact's grid (10 n x n quads over 10 h x h, counter-clockwise), its nodes come
    first (the script reads the block's nodes by their index), and the contact edges are
    n x 10 segments on the block's bottom and 12 on the wall's top, both at y = 0."""
    from benchmarks.bench_akantu import write_mesh

    n, h = 3, 0.01
    path = tmp_path / "layer.msh"
    write_mesh(path, n, h)
    text = path.read_text().split("\n")
    nodes = text[text.index("$Nodes") + 2:text.index("$EndNodes")]
    xy = np.array([[float(v) for v in line.split()[1:3]] for line in nodes])
    block = (10 * n + 1) * (n + 1)
    assert len(xy) == block + 2 * 13
    assert np.allclose(xy[block - 1], (10 * h, h)) and np.all(xy[block:, 1] <= 0.0)
    elements = [line.split() for line in text[text.index("$Elements") + 2:text.index("$EndElements")]]
    quads = [[int(v) - 1 for v in e[5:]] for e in elements if e[1] == "3"]
    lines = {tag: [[int(v) - 1 for v in e[5:]] for e in elements if e[1] == "1" and e[3] == tag] for tag in "34"}
    assert len(quads) == 10 * n * n + 12
    assert len(lines["3"]) == 10 * n and len(lines["4"]) == 12
    for q in quads:  # positive area: counter-clockwise
        x, y = xy[q, 0], xy[q, 1]
        assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0
    assert all(xy[i, 1] == 0.0 for seg in lines["3"] + lines["4"] for i in seg)
    assert all(i < block for seg in lines["3"] for i in seg) and all(i >= block for seg in lines["4"] for i in seg)


def test_materials_benchmark_runs_every_model_with_the_reference_return():
    """`make bench`'s materials rows run (a small grid, short timings): every model, the
    Johnson–Cook ones also with the reference return swapped into the stage, every cell yielding.
    Timings are printed by the benchmark, never asserted."""
    from benchmarks.bench_materials import bench_materials

    rows = bench_materials(0.02, 20, (1,))
    assert len(rows) == 7
    assert sum("reference" in str(r) for r in rows) == 2
