#!/usr/bin/env python3
"""Reads and writes an mpcflow checkpoint (docs/checkpoint.md): name -> array.array (or str for text).

    scripts/read_checkpoint.py runs/long/checkpoint          # lists the arrays (checksum verified)
    from read_checkpoint import read_checkpoint; c = read_checkpoint("runs/long/checkpoint")
    x = numpy.asarray(c["solvent.x"]).reshape(3, -1).T      # N x 3 (stored all x, all y, all z)
    write_checkpoint("start/checkpoint", c)                  # the records in their order, new checksum
"""
import array
import os
import struct
import sys

TYPES = {0: "B", 1: "i", 2: "q", 3: "I", 4: "f", 5: "d"}  # sizes 1, 4, 8, 4, 4, 8 on Linux


def fnv1a(data):
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def read_checkpoint(path, verify=True):
    data = open(path, "rb").read()
    if data[:8] != b"MPCFCKPT":
        raise ValueError(f"{path}: not an mpcflow checkpoint")
    if len(data) < 32 or data[-8:] != b"MPCFEND\0":
        raise ValueError(f"{path}: truncated checkpoint")
    version, n = struct.unpack_from("<II", data, 8)
    if version != 1:
        raise ValueError(f"{path}: format version {version}, this reader knows 1")
    body = len(data) - 16
    if verify and struct.unpack_from("<Q", data, body)[0] != fnv1a(data[:body]):
        raise ValueError(f"{path}: corrupted checkpoint (checksum mismatch)")
    out, at = {}, 16
    for _ in range(n):
        (length,) = struct.unpack_from("<H", data, at)
        name = data[at + 2:at + 2 + length].decode()
        at += 2 + length
        kind, count = struct.unpack_from("<BQ", data, at)
        at += 9
        arr = array.array(TYPES[kind])
        arr.frombytes(data[at:at + count * arr.itemsize])
        at += count * arr.itemsize
        out[name] = arr.tobytes().decode() if kind == 0 else arr
    return out


def write_checkpoint(path, records):
    """Writes records (as read_checkpoint returns them) in their order, then the checksum and the
    end marker; written to path + ".partial" and renamed, so no half-written checkpoint is left."""
    kinds = {code: kind for kind, code in TYPES.items()}
    out = bytearray(b"MPCFCKPT" + struct.pack("<II", 1, len(records)))
    for name, value in records.items():
        data = value.encode() if isinstance(value, str) else value.tobytes()
        kind = 0 if isinstance(value, str) else kinds[value.typecode]
        out += struct.pack("<H", len(name)) + name.encode() + struct.pack("<BQ", kind, len(value) if kind else len(data)) + data
    out += struct.pack("<Q", fnv1a(out)) + b"MPCFEND\0"
    with open(path + ".partial", "wb") as f:
        f.write(out)
    os.replace(path + ".partial", path)


if __name__ == "__main__":
    for name, value in read_checkpoint(sys.argv[1], verify=len(sys.argv) < 3).items():
        desc = f"text, {len(value)} characters" if isinstance(value, str) else f"{value.typecode}, {len(value)} values"
        print(f"{name}: {desc}")
