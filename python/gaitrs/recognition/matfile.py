"""Numeric arrays from a MATLAB level-5 MAT-file (``save -v6`` / ``-v7``), with numpy and zlib.

Enough of the format (MathWorks, *MAT-File Format*, 2023, ch. 1) for the real-data tests: a
128-byte header, then data elements, each maybe zlib-compressed (``miCOMPRESSED``); every
top-level ``miMATRIX`` of a numeric class becomes an array in its class's dtype, in MATLAB's
column-major order. Other classes (cells, structs, sparse, char) and v7.3 (HDF5) files are
refused with a clear message, not misread.
"""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["read_mat"]

_HEADER = 128
_MI_MATRIX, _MI_COMPRESSED = 14, 15
_DATA_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 9: "f8", 12: "i8", 13: "u8"}
_CLASSES = {6: "f8", 7: "f4", 8: "i1", 9: "u1", 10: "i2", 11: "u2", 12: "i4", 13: "u4", 14: "i8", 15: "u8"}


def _element(buffer: bytes, offset: int, order: str) -> tuple[int, bytes, int]:
    """The data element at ``offset``: its type, its data and the offset of the next one
    (elements are padded to 8 bytes, but for compressed ones)."""
    first, second = struct.unpack_from(order + "II", buffer, offset)
    if first >> 16:  # small data element: type and size in one word, data in the next
        size = first >> 16
        return first & 0xFFFF, buffer[offset + 4 : offset + 4 + size], offset + 8
    start = offset + 8
    padding = 0 if first == _MI_COMPRESSED else -second % 8
    return first, buffer[start : start + second], start + second + padding


def _matrix(data: bytes, order: str, path: str) -> tuple[str, np.ndarray]:
    """The name and array of one ``miMATRIX`` element's data."""
    _, flags, offset = _element(data, 0, order)
    _, dims, offset = _element(data, offset, order)
    _, name, offset = _element(data, offset, order)
    label = name.decode("ascii")
    array_class = struct.unpack_from(order + "I", flags)[0] & 0xFF
    if array_class not in _CLASSES:
        raise InvalidInputError(f"{path}: {label!r} is of MATLAB class {array_class}, not a numeric array")
    kind, real, _ = _element(data, offset, order)
    shape = np.frombuffer(dims, order + "i4")
    values = np.frombuffer(real, order + _DATA_TYPES[kind]).astype(_CLASSES[array_class])
    return label, values.reshape(tuple(shape), order="F")


def read_mat(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Every numeric array of the MAT-file at ``path``, by its variable name."""
    buffer = Path(path).read_bytes()
    if len(buffer) < _HEADER or not buffer.startswith(b"MATLAB 5.0 MAT-file"):
        raise InvalidInputError(f"{path}: not a MATLAB level-5 MAT-file")
    order = "<" if buffer[126:128] == b"IM" else ">"
    if struct.unpack_from(order + "H", buffer, 124)[0] == 0x0200:
        raise InvalidInputError(f"{path}: a v7.3 (HDF5) MAT-file; read it with h5py")
    arrays, offset = {}, _HEADER
    while offset + 8 <= len(buffer):
        kind, data, offset = _element(buffer, offset, order)
        if kind == _MI_COMPRESSED:
            kind, data, _ = _element(zlib.decompress(data), 0, order)
        if kind == _MI_MATRIX:
            name, array = _matrix(data, order, str(path))
            arrays[name] = array
    return arrays
