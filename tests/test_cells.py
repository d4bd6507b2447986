"""Neighbour search against brute force (as PySPH tests its NNPS)."""
import numpy as np
import pytest

from sphflume import _core


def brute_force(x, z, radius):
    d2 = (x[:, None] - x[None, :]) ** 2 + (z[:, None] - z[None, :]) ** 2
    return [set(np.nonzero(row <= radius * radius)[0] + 1) for row in d2]


# method 0: the full block of cells; 1: rows trimmed to the disc (the pair loops'
# boundary and gathering sweeps); 2: the trimmed half stencil of the symmetric fluid
# sweep, each pair found once and entered for both particles.
@pytest.mark.parametrize("method", [0, 1, 2])
@pytest.mark.parametrize("seed,layout", [(0, "uniform"), (1, "clustered"), (2, "lattice"), (3, "outside")])
def test_neighbour_lists_equal_brute_force(seed, layout, method):
    rng = np.random.default_rng(seed)
    n, radius = 1500, 0.05
    if layout == "uniform":
        x, z = rng.uniform(0, 1, n), rng.uniform(0, 0.6, n)
    elif layout == "clustered":
        c = rng.uniform(0, 1, (10, 2))
        k = rng.integers(0, 10, n)
        x, z = c[k, 0] + rng.normal(0, 0.03, n), c[k, 1] + rng.normal(0, 0.03, n)
    elif layout == "lattice":  # distances exactly equal to the radius are the edge case
        g = np.arange(40) * 0.025
        X, Z = np.meshgrid(g, g)
        x, z = X.ravel(), Z.ravel()
        n = x.size
    else:
        x, z = rng.uniform(-0.5, 1.5, n), rng.uniform(-0.5, 1.5, n)
    box = (0.0, 1.0, 0.0, 1.0) if layout == "outside" else (x.min(), x.max(), z.min(), z.max())
    counts, nbr = _core.sph_neighbours(x, z, radius, *box, 1500, method)
    assert counts.max() <= 1500
    inside = (x >= box[0]) & (x <= box[1]) & (z >= box[2]) & (z <= box[3])
    ref = brute_force(x[inside], z[inside], radius)
    idx = np.nonzero(inside)[0]
    for k, a in enumerate(idx):
        got = set(nbr[: counts[a], a])
        assert got == {idx[j - 1] + 1 for j in ref[k]}, f"particle {a}"
        assert counts[a] == len(got), f"particle {a}: a pair found twice"
    assert np.all(counts[~inside] == 0)
