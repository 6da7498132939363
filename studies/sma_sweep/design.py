"""The samples of a study: random draws times the grid.

Each of the study's `samples` draws takes one value from every random (uniform, normal,
truncnormal, list) parameter; each draw then runs at every point of the grid (the cartesian
product of the grid parameters), so strategies or references on a grid are compared on the
same plants. Sample id = draw * grid_points + grid_index.
"""

import itertools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Sample:
    id: int
    draw: int
    grid: int
    values: dict  # parameter name -> value (Python float, int or bool)


def _native(v):
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def grid_points(study):
    """The grid's points: tuples of {name: value}, in cartesian-product order."""
    grid = [p for p in study.varied if p.dist.is_grid]
    return [dict(zip([p.name for p in grid], combo))
            for combo in itertools.product(*[p.dist.values for p in grid])]


def samples(study):
    """Every sample of the study, by id."""
    random_params = [p for p in study.varied if not p.dist.is_grid]
    draws = {}
    for index, p in enumerate(random_params):
        rng = np.random.default_rng(np.random.SeedSequence(entropy=study.seed, spawn_key=(index,)))
        draws[p.name] = [_native(v) for v in p.dist.draw(rng, study.samples)]
    points = grid_points(study)
    out = []
    for d in range(study.samples):
        drawn = {name: values[d] for name, values in draws.items()}
        for g, point in enumerate(points):
            values = {p.name: (drawn[p.name] if p.name in drawn else point[p.name]) for p in study.varied}
            out.append(Sample(id=d * len(points) + g, draw=d, grid=g, values=values))
    return out
