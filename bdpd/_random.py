"""Seed handling shared by the random models (road, transverse position, noise, truck).

Every random function of bdpd takes a keyword ``seed`` that is an ``int`` (>= 0), a
:class:`numpy.random.SeedSequence` or a :class:`numpy.random.Generator`, and draws from
``numpy.random.default_rng(seed)``. The same ``int`` or the same ``SeedSequence`` always
gives bit-for-bit the same result; a ``Generator`` is consumed (its state advances), so
two calls with the same ``Generator`` object give different, but reproducible, draws.
"""

import numpy as np

Seed = int | np.random.SeedSequence | np.random.Generator
"""Accepted seed types: ``int`` >= 0, ``numpy.random.SeedSequence`` or ``Generator``."""


def _check_seed(name: str, seed: Seed) -> None:
    if isinstance(seed, bool) or not isinstance(
        seed, int | np.integer | np.random.SeedSequence | np.random.Generator
    ):
        raise ValueError(
            f"{name} must be an int >= 0, a numpy.random.SeedSequence or a "
            f"numpy.random.Generator, got {seed!r}"
        )
    if isinstance(seed, int | np.integer) and seed < 0:
        raise ValueError(f"{name} must be >= 0 when given as an int, got {seed!r}")


def rng(seed: Seed, *, name: str = "seed") -> np.random.Generator:
    """Return ``numpy.random.default_rng(seed)`` after checking the seed type.

    Raises
    ------
    ValueError
        If ``seed`` is not an ``int`` >= 0, a ``SeedSequence`` or a ``Generator``
        (``None``, floats, strings and booleans are refused so that every result is
        reproducible).
    """
    _check_seed(name, seed)
    if isinstance(seed, np.integer):
        seed = int(seed)
    return np.random.default_rng(seed)


def spawn(seed: Seed, n: int, *, name: str = "seed") -> list[np.random.Generator]:
    """Return ``n`` statistically independent generators derived from ``seed``.

    For an ``int`` or a ``SeedSequence`` the children are
    ``SeedSequence(...).spawn(n)``; a ``SeedSequence`` given by the caller is copied
    first, so it is not modified and the same object always gives the same children.
    For a ``Generator`` the children are ``Generator.spawn(n)`` (its seed sequence
    advances, like its state does when drawing).
    """
    _check_seed(name, seed)
    if isinstance(seed, np.random.Generator):
        return seed.spawn(n)
    if isinstance(seed, np.random.SeedSequence):
        ss = np.random.SeedSequence(
            seed.entropy,
            spawn_key=seed.spawn_key,
            pool_size=seed.pool_size,
            n_children_spawned=seed.n_children_spawned,
        )
    else:
        ss = np.random.SeedSequence(int(seed))
    return [np.random.default_rng(child) for child in ss.spawn(n)]


def describe_seed(seed: Seed) -> int | dict | str:
    """JSON-serialisable record of ``seed`` (for metadata of generated data).

    An ``int`` as is; a ``SeedSequence`` as ``{"entropy": ..., "spawn_key": [...]}``;
    a ``Generator`` only as the string ``"numpy.random.Generator"`` (its state at the
    time of the call is not recorded, so such results cannot be regenerated from the
    record).
    """
    _check_seed("seed", seed)
    if isinstance(seed, np.random.Generator):
        return "numpy.random.Generator"
    if isinstance(seed, np.random.SeedSequence):
        entropy = seed.entropy
        if not isinstance(entropy, int):
            entropy = [int(e) for e in np.atleast_1d(entropy)]
        return {"entropy": entropy, "spawn_key": [int(k) for k in seed.spawn_key]}
    return int(seed)
