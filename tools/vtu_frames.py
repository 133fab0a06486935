#!/usr/bin/env python3
"""Reads the particle frames ibdem writes (frames/particles_NNNNNN.vtu:
inline binary since 0.5, appended data before, base64 or raw, zlib-compressed
or not, UInt32 headers) and the times from
series.pvd, in plain Python 3 (no numpy, no VTK). Used by the analysis
tools in tools/; ParaView reads the same files.

    from vtu_frames import frames
    for t, arrays in frames(run_dir):      # arrays["velocity"] = [(vx, vy, vz), ...]
        ...
"""
import base64
import os
import re
import struct
import zlib

_TYPES = {"Float64": "d", "Float32": "f", "Int32": "i", "Int64": "q", "UInt8": "B", "UInt32": "I", "UInt64": "Q"}


def _wanted(attrs, fmt, names):
    """Whether to read the array: in this layout, asked for, of a number type."""
    return attrs.get("format") == fmt and (not names or attrs.get("Name") in names) and attrs.get("type") in _TYPES


def _values(attrs, raw):
    """The decoded bytes as numbers, tuples when the array has several components."""
    code = _TYPES[attrs["type"]]
    ncomp = int(attrs.get("NumberOfComponents", "1"))
    vals = struct.unpack("<%d%s" % (len(raw) // struct.calcsize(code), code), raw)
    return vals if ncomp == 1 else [vals[i:i + ncomp] for i in range(0, len(vals), ncomp)]


def read_vtu(path, names=None):
    """{array name: list of values (tuples when it has several components)}
    for the point arrays (and 'Points'); only `names` if given."""
    with open(path, "rb") as f:
        data = f.read()
    if b"<AppendedData" not in data:
        return _read_inline(path, data.decode(), names)
    start = data.index(b"<AppendedData")
    head = data[:start].decode()
    enc = re.search(rb'encoding="(\w+)"', data[start:start + 100]).group(1)
    blob = data[data.index(b"_", start) + 1:]
    if enc == b"base64":
        blob = blob[:blob.index(b"</AppendedData")].strip()
    compressed = 'compressor="vtkZLibDataCompressor"' in head
    if 'header_type="UInt32"' not in head:
        raise ValueError(path + ": only UInt32 headers are read")
    out = {}
    for m in re.finditer(r"<DataArray([^>]*)/?>", head):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        if not _wanted(attrs, "appended", names):
            continue
        off = int(attrs["offset"])
        if enc == b"base64":
            raw = _base64_array(blob, off, compressed)
        elif compressed:
            nblocks, _, _ = struct.unpack_from("<3I", blob, off)
            sizes = struct.unpack_from("<%dI" % nblocks, blob, off + 12)
            pos = off + 12 + 4 * nblocks
            raw = b""
            for s in sizes:
                raw += zlib.decompress(blob[pos:pos + s])
                pos += s
        else:
            (nbytes,) = struct.unpack_from("<I", blob, off)
            raw = blob[off + 4:off + 4 + nbytes]
        out[attrs["Name"]] = _values(attrs, raw)
    return out


def _read_inline(path, text, names):
    """Frames with every array inline (format="binary": base64 of the header,
    then base64 of the (compressed) data, in the DataArray element)."""
    compressed = 'compressor="vtkZLibDataCompressor"' in text
    if 'header_type="UInt32"' not in text:
        raise ValueError(path + ": only UInt32 headers are read")
    out = {}
    for m in re.finditer(r"<DataArray([^>]*)>([A-Za-z0-9+/=\s]*)", text):  # the data precede any InformationKey
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        if _wanted(attrs, "binary", names):
            out[attrs["Name"]] = _values(attrs, _base64_array(m.group(2).strip().encode(), 0, compressed))
    return out


def _base64_array(blob, off, compressed):
    """VTK's base64 appended data: the header and the (compressed) data are
    encoded separately, each padded to a multiple of 4 characters."""
    def dec(pos, nbytes):
        nchar = 4 * ((nbytes + 2) // 3)
        return base64.b64decode(blob[pos:pos + nchar]), pos + nchar
    if not compressed:
        head, pos = dec(off, 4)
        (nbytes,) = struct.unpack("<I", head)
        return dec(pos, nbytes)[0]
    head, _ = dec(off, 12)
    nblocks = struct.unpack_from("<I", head)[0]
    head, pos = dec(off, 12 + 4 * nblocks)
    sizes = struct.unpack_from("<%dI" % nblocks, head, 12)
    comp, _ = dec(pos, sum(sizes))
    raw, at = b"", 0
    for s in sizes:
        raw += zlib.decompress(comp[at:at + s])
        at += s
    return raw


def frame_times(run_dir, prefix="particles_"):
    """[(t, path)] of the particle frames listed in series.pvd, in time order."""
    with open(os.path.join(run_dir, "series.pvd")) as f:
        text = f.read()
    out = []
    for m in re.finditer(r'<DataSet[^>]*timestep="([^"]+)"[^>]*file="([^"]+)"', text):
        if os.path.basename(m.group(2)).startswith(prefix):
            out.append((float(m.group(1)), os.path.join(run_dir, m.group(2))))
    return sorted(out)


def frames(run_dir, names=None):
    for t, path in frame_times(run_dir):
        yield t, read_vtu(path, names)
