"""Just enough of protobuf's wire format to read a Foxglove message's top-level fields back
in a test, without a protobuf library: field number to the values it holds, in order."""

from __future__ import annotations

import struct


def _varint(data: bytes, at: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        byte = data[at]
        at += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, at


def fields(data: bytes) -> dict[int, list[int | bytes | float]]:
    """The top-level fields of an encoded message: varints as ints, length-delimited ones as
    bytes (strings, nested messages, packed data), fixed 64-bit ones as doubles."""
    found: dict[int, list[int | bytes | float]] = {}
    at = 0
    while at < len(data):
        key, at = _varint(data, at)
        number, kind = key >> 3, key & 7
        value: int | bytes | float
        if kind == 0:
            value, at = _varint(data, at)
        elif kind == 2:
            length, at = _varint(data, at)
            value, at = data[at : at + length], at + length
        elif kind == 1:
            (value,), at = struct.unpack_from("<d", data, at), at + 8
        elif kind == 5:
            (value,), at = struct.unpack_from("<f", data, at), at + 4
        else:
            raise ValueError(f"wire type {kind} is not read here")
        found.setdefault(number, []).append(value)
    return found
