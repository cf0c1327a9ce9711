"""The one ndarray serializer between the kernel and the widgets' JS (``js/codec.js``).

A numpy array travels as ``{"dtype": str, "shape": [int, ...], "buffer": <bytes>}`` with the
bytes little-endian and C-ordered, so Jupyter sends them as a binary buffer (no JSON number
formatting, float64 kept bit-exact). In traits the bytes sit in the state itself (ipywidgets
extracts nested ``memoryview``s into buffers); in custom messages ``buffer`` is an index into
the message's buffer list (see :func:`pack_message`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import traitlets

__all__ = ["DTYPES", "array_to_json", "array_from_json", "pack_message", "array_serialization", "NDArray"]

# The dtypes JS has typed arrays for (codec.js maps each to its TypedArray class).
DTYPES = ("float64", "float32", "int32", "uint32", "int16", "uint16", "int8", "uint8")
_INT32 = np.iinfo(np.int32)


def _wire_array(value) -> np.ndarray:
    """A C-contiguous little-endian array of a JS-typed-array dtype (lossless or an error)."""
    a = np.asarray(value)
    if a.dtype == np.bool_:
        a = a.astype(np.uint8)
    elif a.dtype.kind in "iu" and a.dtype.itemsize == 8:
        # JS has no plain 64-bit integer array; indices fit in int32 or the data is wrong here.
        if a.size and (a.min() < _INT32.min or a.max() > _INT32.max):
            raise ValueError(f"integer array with values in [{a.min()}, {a.max()}] does not fit in int32")
        a = a.astype(np.int32)
    elif a.dtype.kind == "f" and a.dtype.itemsize == 2:
        a = a.astype(np.float32)
    name = a.dtype.newbyteorder("=").name
    if name not in DTYPES:
        raise TypeError(f"cannot send an array of dtype {a.dtype} to JS; use one of {', '.join(DTYPES)}")
    return np.ascontiguousarray(a, dtype=np.dtype(name).newbyteorder("<"))


def array_to_json(value, widget=None) -> dict | None:
    """numpy array -> ``{"dtype", "shape", "buffer": memoryview}`` (None stays None)."""
    if value is None:
        return None
    a = _wire_array(value)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "buffer": memoryview(a.tobytes())}


def array_from_json(value, widget=None) -> np.ndarray | None:
    """``{"dtype", "shape", "buffer"}`` from JS -> a new writable numpy array.

    Also accepts a plain nested list of numbers (what a JS client sends without the codec).
    Raises ``ValueError`` naming what is wrong with a malformed value.
    """
    if value is None:
        return None
    if isinstance(value, (list, tuple)):
        a = np.array(value, dtype=np.float64)
        return a
    if not isinstance(value, dict):
        raise ValueError(f"expected an encoded array dict with dtype/shape/buffer, got {type(value).__name__}")
    missing = {"dtype", "shape", "buffer"} - set(value)
    if missing:
        raise ValueError(f"encoded array is missing {sorted(missing)}")
    dtype = value["dtype"]
    if dtype not in DTYPES:
        raise ValueError(f"encoded array has dtype {dtype!r}; expected one of {', '.join(DTYPES)}")
    shape = value["shape"]
    if not isinstance(shape, (list, tuple)) or not all(isinstance(s, int) and s >= 0 for s in shape):
        raise ValueError(f"encoded array has a bad shape {shape!r}")
    buf = value["buffer"]
    if not isinstance(buf, (bytes, bytearray, memoryview)):
        raise ValueError(f"encoded array buffer must be bytes, got {type(buf).__name__}")
    dt = np.dtype(dtype).newbyteorder("<")
    n = int(np.prod(shape, dtype=np.int64))
    nbytes = memoryview(buf).nbytes
    if nbytes != n * dt.itemsize:
        raise ValueError(
            f"encoded array of shape {list(shape)} and dtype {dtype} needs {n * dt.itemsize} bytes, got {nbytes}"
        )
    return np.frombuffer(buf, dtype=dt).astype(dt.newbyteorder("="), copy=True).reshape(shape)


array_serialization = {"to_json": array_to_json, "from_json": array_from_json}


def _encode(obj, buffers: list):
    if isinstance(obj, np.ndarray):
        a = _wire_array(obj)
        buffers.append(memoryview(a.tobytes()))
        return {"dtype": a.dtype.name, "shape": list(a.shape), "buffer": len(buffers) - 1}
    if isinstance(obj, dict):
        return {k: _encode(v, buffers) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_encode(v, buffers) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def pack_message(content: Any) -> tuple[Any, list[memoryview]]:
    """Replace every ndarray in a message by ``{"dtype", "shape", "buffer": index}``.

    Returns (content, buffers) for ``widget.send(content, buffers)``; codec.js ``decode`` takes
    the message and its buffers and gives typed arrays back.
    """
    buffers: list[memoryview] = []
    return _encode(content, buffers), buffers


class NDArray(traitlets.TraitType):
    """A numpy array trait (or None), coerced to ``dtype`` and optionally checked for ``ndim``."""

    info_text = "a numpy array"

    def __init__(self, default_value=None, dtype=np.float64, ndim: int | None = None, **kwargs):
        self._dtype = np.dtype(dtype) if dtype is not None else None
        self._ndim = ndim
        kwargs.setdefault("allow_none", True)
        super().__init__(default_value=default_value, **kwargs)

    def validate(self, obj, value):
        if value is None:
            if self.allow_none:
                return None
            self.error(obj, value)
        try:
            a = np.array(value, dtype=self._dtype)
        except (TypeError, ValueError) as e:
            raise traitlets.TraitError(f"{self.name}: cannot convert to a {self._dtype} array: {e}") from None
        if self._ndim is not None and a.ndim != self._ndim:
            raise traitlets.TraitError(f"{self.name}: expected a {self._ndim}-d array, got shape {a.shape}")
        a.setflags(write=False)
        return a
