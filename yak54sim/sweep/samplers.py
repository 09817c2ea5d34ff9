"""Uniforms for the drawn ``vary:`` keys, one per (run, key), from the sweep's sampler.

* ``random``: run ``k`` and key ``name`` draw one uniform from
  ``SeedSequence(seed, spawn_key=(k, stable_hash(name)))``: a key's draws depend on the seed, the
  run index and its own name only. Adding, removing or reordering other keys, or changing
  ``runs``, leaves them as they were.
* ``lhs``: a one-dimensional Latin hypercube per key (``scipy.stats.qmc.LatinHypercube``, d = 1,
  its strata permuted by a generator of the key's name): each key is stratified into ``runs``
  equal-probability bins, one run per bin, independently of the other keys (which is what an LHS
  design is). A key's draws depend on the seed, its name and ``runs``; adding a key leaves the
  other keys' draws as they were.
* ``sobol``: one scrambled Sobol point set (``scipy.stats.qmc.Sobol``) over all drawn keys,
  dimensions assigned in sorted key-name order (never the file's order). A Sobol set is one joint
  design, so adding a key gives a new design: use ``random`` or ``lhs`` when keys will be added
  to a sweep whose runs must stay. ``runs`` must be a power of two (the balance properties of
  the set).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from yak54sim.sweep.seeding import key_rng, key_stream_rng

SAMPLERS = ("random", "lhs", "sobol")
SOBOL_STREAM = "@sobol"
"""Name of the generator that scrambles the Sobol set."""


def uniforms(sampler: str, seed: int, names: Sequence[str], n_runs: int) -> dict[str, np.ndarray]:
    """``{name: uniforms of runs 0 .. n_runs - 1}`` for the drawn keys ``names``."""
    if sampler == "random":
        return {
            name: np.array([key_rng(seed, k, name).random() for k in range(n_runs)])
            for name in names
        }
    from scipy.stats import qmc

    if sampler == "lhs":
        return {
            name: qmc.LatinHypercube(d=1, rng=key_stream_rng(seed, name)).random(n_runs)[:, 0]
            for name in names
        }
    if sampler == "sobol":
        order = sorted(names)
        if not order:
            return {}
        if n_runs & (n_runs - 1):
            raise ValueError(f"runs = {n_runs}: the sobol sampler needs a power of two")
        points = qmc.Sobol(d=len(order), scramble=True, rng=key_stream_rng(seed, SOBOL_STREAM))
        table = points.random(n_runs)
        return {name: table[:, i] for i, name in enumerate(order)}
    raise ValueError(f"sampler {sampler!r}: use one of {', '.join(SAMPLERS)}")
