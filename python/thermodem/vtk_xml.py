"""Reads the VTK XML files thermodem writes (.vtu, .vti): binary appended data compressed
with zlib (header_type UInt64, vtkZLibDataCompressor), or ASCII arrays (older runs).

    root, arrays = read_vtk(path)   # the XML head (ElementTree) and {name: numpy array}
"""
import struct
import xml.etree.ElementTree as ET
import zlib

import numpy as np

TYPES = {"Float64": np.float64, "Float32": np.float32, "Int64": np.int64, "Int32": np.int32,
         "UInt8": np.uint8, "Int8": np.int8, "UInt64": np.uint64, "String": np.uint8}


def _decompress(data, offset):
    """The bytes of one appended array at `offset` (its zlib block header first)."""
    blocks, block, last = struct.unpack_from("<QQQ", data, offset)
    sizes = struct.unpack_from(f"<{blocks}Q", data, offset + 24)
    pos = offset + 24 + 8 * blocks
    out = bytearray()
    for size in sizes:
        out += zlib.decompress(data[pos:pos + size])
        pos += size
    return bytes(out)


def read_vtk(path):
    raw = open(path, "rb").read()
    start = raw.find(b"<AppendedData")
    if start < 0:
        root = ET.fromstring(raw)
        data = b""
    else:
        root = ET.fromstring(raw[:start] + b"</VTKFile>")
        data = raw[raw.index(b"_", start) + 1:]
    arrays = {}
    for a in list(root.iter("DataArray")) + list(root.iter("Array")):
        dtype = TYPES[a.get("type")]
        if a.get("format") == "appended":
            values = np.frombuffer(_decompress(data, int(a.get("offset"))), dtype=dtype)
        else:
            values = np.array((a.text or "").split(), dtype=dtype if dtype != np.uint8 else int)
        if a.get("type") == "String":
            values = [s.decode() for s in bytes(values).split(b"\0")[:-1]]
        arrays[a.get("Name")] = values
    return root, arrays
