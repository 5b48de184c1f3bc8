"""Per-process caches of CasADi Functions derived from other Functions, keyed by content.

Every OCP builds its own model, so the same graph arrives as a new Function object in the 2N
re-solve, in each of a study's solves, in a benchmark's repeats and in each spectral-radius
round: what is derived from it (variational integrators, interval Jacobians and Hessians) is
keyed by a digest of its serialized form (:func:`content_key`), not by its identity, and kept in
small first-in-first-out caches (:func:`remember`, looked up and filled by :func:`cached`).
"""

from __future__ import annotations

import hashlib
import uuid
from collections.abc import Callable
from typing import Any

import casadi as ca

#: Entries a cache keeps (the oldest goes first).
CACHE_SIZE = 16

# id(function) -> (function, digest): one object's digest is computed once (8 ms for a
# finite-span ode); the function is held so that its id is not reused while it is cached
_digests: dict[int, tuple[ca.Function, str]] = {}


def remember(cache: dict, key: Any, value: Any) -> Any:
    """``value`` stored under ``key`` in ``cache``, which keeps at most :data:`CACHE_SIZE` entries."""
    if len(cache) >= CACHE_SIZE:
        cache.pop(next(iter(cache)))
    cache[key] = value
    return value


def cached(cache: dict, key: Any, build: Callable[[], Any]) -> Any:
    """``cache[key]``, or ``build()`` stored there (:func:`remember`) the first time: one lookup, so an
    eviction between a check and a read cannot lose the entry."""
    value = cache.get(key)
    return remember(cache, key, build()) if value is None else value


def content_key(function: ca.Function) -> str:
    """A digest of ``function``'s serialized form: equal for the same graph built twice."""
    known = _digests.get(id(function))
    if known is not None and known[0] is function:
        return known[1]
    try:
        digest = hashlib.sha256(function.serialize().encode()).hexdigest()
    except RuntimeError:  # a Function CasADi cannot serialize (a Python callback): its own key,
        digest = f"unserialized {uuid.uuid4().hex}"  # never shared with another object
    return remember(_digests, id(function), (function, digest))[1]
