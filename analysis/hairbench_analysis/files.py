"""Readers for hairbench's binary files (layouts in the README's "Files" section).

- rays:   little-endian float32 x 8 per ray: ox oy oz dx dy dz tnear tfar
- hits:   per ray float32 t (+inf on a miss), then uint32 curve index (0xFFFFFFFF on a miss)
- curves: float32 x 16 per curve: 4 control points of x y z radius, in curve-index order
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

NO_HIT = 0xFFFFFFFF

RAY_DTYPE = np.dtype([("org", "<f4", 3), ("dir", "<f4", 3), ("tnear", "<f4"), ("tfar", "<f4")])
HIT_DTYPE = np.dtype([("t", "<f4"), ("curve", "<u4")])
CURVE_DTYPE = np.dtype([("cp", "<f4", (4, 4))])


def _read(path: str | Path, dtype: np.dtype, what: str) -> np.ndarray:
    data = Path(path).read_bytes()
    if len(data) % dtype.itemsize:
        raise ValueError(f"{path}: {what} file of {len(data)} bytes is not a whole number of "
                         f"{dtype.itemsize}-byte records")
    return np.frombuffer(data, dtype=dtype)


def read_rays(path: str | Path) -> np.ndarray:
    return _read(path, RAY_DTYPE, "ray")


def read_hits(path: str | Path) -> np.ndarray:
    return _read(path, HIT_DTYPE, "hit")


def read_curves(path: str | Path) -> np.ndarray:
    """Shape (curves, 4, 4): control point, then x y z radius."""
    return _read(path, CURVE_DTYPE, "curve")["cp"]
