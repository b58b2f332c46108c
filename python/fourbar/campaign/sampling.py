"""The campaign's samples: a matrix of parameter values, one row per landing,
drawn on the client from the spec's seed alone (so the same whatever the
workers).

- sobol: scipy's scrambled Sobol' sequence; lhs: scipy's Latin hypercube;
  random: numpy's PCG64 generator; all give points u in [0, 1)^d, mapped per
  parameter: uniform [lo, hi] -> lo + u (hi - lo); normal [mean, sigma] ->
  mean + sigma Phi^-1(u); values [v0, ..., vk-1] -> v_floor(u k).
- grid: the full factorial: each values list as it is, each uniform range at
  L evenly spaced points from lo to hi, each normal at the quantiles
  (i + 1/2) / L; L is the largest number of levels that keeps the product
  within `samples` (at least 2). The grid's size is the product."""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .landing_spec import LandingSpec
    from .spec import Spec


def _unit(sampler: str, n: int, d: int, seed: int) -> NDArray[np.float64]:
    if d == 0:
        return np.zeros((n, 0))
    if sampler == "random":
        return np.random.default_rng(seed).random((n, d))
    from scipy.stats import qmc

    if sampler == "sobol":
        engine = qmc.Sobol(d, scramble=True, rng=np.random.default_rng(seed))
    else:
        engine = qmc.LatinHypercube(d, rng=np.random.default_rng(seed))
    with warnings.catch_warnings():
        # Sobol' balance properties want n = 2^m; any n is still a valid design.
        warnings.simplefilter("ignore", UserWarning)
        return engine.random(n)


def _map(kind: str, values: Sequence[float], u: NDArray[np.float64]) -> NDArray[np.float64]:
    if kind == "uniform":
        lo, hi = values
        return lo + u * (hi - lo)
    if kind == "normal":
        from scipy.stats import norm

        mean, sigma = values
        return mean + sigma * norm.ppf(np.clip(u, 1e-12, 1 - 1e-12))
    k = len(values)
    return np.asarray(values)[np.minimum((u * k).astype(np.int64), k - 1)]


def _grid(spec: Spec | LandingSpec) -> NDArray[np.float64]:
    lists = [(name, kind, v) for name, (kind, v) in spec.vary.items()]
    discrete = math.prod(len(v) for _, kind, v in lists if kind == "values")
    continuous = sum(1 for _, kind, _ in lists if kind != "values")
    levels = 1
    if continuous:
        budget = max(spec.samples or 0, 1) / discrete
        levels = max(2, int(math.floor(budget ** (1.0 / continuous) + 1e-9)))
    axes = []
    for _, kind, v in lists:
        if kind == "values":
            axes.append(list(v))
        elif kind == "uniform":
            axes.append(list(np.linspace(v[0], v[1], levels)))
        else:
            from scipy.stats import norm

            axes.append(list(v[0] + v[1] * norm.ppf((np.arange(levels) + 0.5) / levels)))
    rows = list(itertools.product(*axes)) if axes else [()]
    return np.array(rows, dtype=np.float64).reshape(len(rows), len(lists))


def draw(spec: Spec | LandingSpec) -> tuple[list[str], NDArray[np.float64]]:
    """(names, values): the varied parameters' names and an (n, d) float64
    matrix of their values, row i for sample i."""
    names = list(spec.vary)
    if spec.sampler == "grid":
        return names, _grid(spec)
    u = _unit(spec.sampler, spec.samples, len(names), spec.seed)
    cols = [_map(kind, v, u[:, j]) for j, (kind, v) in enumerate(spec.vary.values())]
    values = np.column_stack(cols) if cols else np.zeros((spec.samples, 0))
    return names, np.ascontiguousarray(values, dtype=np.float64)
