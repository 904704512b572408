"""Reading the frames the sph command writes: VTK XML PolyData (.vtp) with
raw appended data, and the .pvd series that lists them with their times."""

from __future__ import annotations

import pathlib
import xml.etree.ElementTree as ET

import numpy as np

_TYPES = {"Float32": "<f4", "Float64": "<f8", "Int32": "<i4", "Int64": "<i8",
          "UInt8": "<u1", "UInt64": "<u8"}


def read_vtp(path) -> dict[str, np.ndarray]:
    """Arrays of a .vtp file by name: 'points' (n, 3) and each point field
    ('density', 'pressure', 'volume', 'velocity' (n, 3), 'id')."""
    data = pathlib.Path(path).read_bytes()
    marker = data.find(b"<AppendedData")
    if marker < 0:
        raise ValueError(f"{path}: no appended data (not written by sph?)")
    start = data.index(b"_", data.index(b">", marker)) + 1
    root = ET.fromstring(data[:marker].decode() + "</VTKFile>")
    byte_order = root.get("byte_order", "LittleEndian")
    header = "<u8" if root.get("header_type") == "UInt64" else "<u4"
    if byte_order == "BigEndian":
        header = ">" + header[1:]
    piece = root.find(".//Piece")
    n = int(piece.get("NumberOfPoints"))
    out = {}
    for parent in ("PointData", "Points"):
        node = piece.find(parent)
        if node is None:
            continue
        for arr in node.findall("DataArray"):
            dtype = _TYPES[arr.get("type")]
            if byte_order == "BigEndian":
                dtype = ">" + dtype[1:]
            comps = int(arr.get("NumberOfComponents", "1"))
            off = start + int(arr.get("offset"))
            hsize = np.dtype(header).itemsize
            nbytes = int(np.frombuffer(data, header, 1, off)[0])
            values = np.frombuffer(data, dtype, nbytes // np.dtype(dtype).itemsize,
                                   off + hsize)
            name = arr.get("Name") or "points"
            out[name] = values.reshape(n, comps) if comps > 1 else values
    return out


def read_pvd(path) -> list[tuple[float, int, pathlib.Path]]:
    """(time, part, file) of every data set of a .pvd series, in order."""
    path = pathlib.Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ValueError(f"{path}: not a whole .pvd series ({e})") from None
    return [(float(d.get("timestep")), int(d.get("part", "0")),
             path.parent / d.get("file"))
            for d in root.iter("DataSet")]


def frames(directory) -> list[tuple[float, pathlib.Path]]:
    """(time, fluid frame) of a run's output directory."""
    directory = pathlib.Path(directory)
    return [(t, f) for t, part, f in read_pvd(directory / "particles.pvd")
            if part == 0]
