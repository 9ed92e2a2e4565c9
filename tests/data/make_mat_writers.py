"""Writes the level-5 MAT-files of tests/data that the MAT reader (crates/gearwear-core/src/io/
mat5.rs) is checked on (crates/gearwear-core/tests/matlab.rs), each read back here by SciPy's
loadmat (an independent reader) before it is kept:

* mat_scipy_kinds.mat — SciPy's savemat, not compressed: a double vector `Data1`, a struct
  `Head_1` of 48 fields (the sample rate `SampFreq`, char, an empty array, a nested struct, a
  cell array, a logical, a complex and an int8 field), a sparse matrix and a 1x2 struct array.
* mat_scipy_kinds_z.mat — the same, compressed.
* mat_libmatio_like.mat — elements written by hand after the format's specification as
  libmatio 1.5 writes them: an empty struct field as an miMATRIX of no bytes, `Data1` written
  twice (the second is the recording: MATLAB's load keeps the last), little endian.
* mat_big_endian.mat — the same variables big endian (byte-order mark "MI").

    python3 tests/data/make_mat_writers.py   (needs numpy and scipy)
"""

import io
import pathlib
import struct

import numpy as np
import scipy.io
import scipy.sparse

here = pathlib.Path(__file__).parent
FS = 20480.0
t = np.arange(2048) / FS
DATA1 = np.sin(2 * np.pi * 475.0 * t) + 0.25 * np.sin(2 * np.pi * 950.0 * t)


def head():
    h = {f"Field{i:02d}": float(i) for i in range(40)}
    h.update(
        {
            "SampFreq": FS,
            "Unit": "m/s^2",
            "Empty": np.zeros((0, 0)),
            "Sub": {"Gain": 2.5, "Name": "accelerometer"},
            "Notes": np.array(["a", "bc"], dtype=object),
            "Flag": np.array([True]),
            "Z": np.array([1 + 2j]),
            "Small": np.array([-3], dtype=np.int8),
        }
    )
    assert len(h) == 48
    return h


def scipy_files():
    pair = np.zeros((1, 2), dtype=[("x", object)])
    pair[0, 0]["x"] = 1.0
    pair[0, 1]["x"] = 2.0
    v = {
        "Data1": DATA1,
        "Head_1": head(),
        "S": scipy.sparse.csc_matrix(np.eye(3)),
        "Pair": pair,
    }
    for name, z in [("mat_scipy_kinds.mat", False), ("mat_scipy_kinds_z.mat", True)]:
        scipy.io.savemat(here / name, v, do_compression=z)
        back = scipy.io.loadmat(here / name, squeeze_me=True)
        assert np.array_equal(back["Data1"], DATA1)
        assert back["Head_1"]["SampFreq"].item() == FS


def element(e, kind, data):
    """One data element: tag (type, size), data, padded to 8 bytes."""
    out = struct.pack(e + "II", kind, len(data)) + data
    return out + b"\0" * (-len(out) % 8)


def matrix(e, name, dims, real=None, cls=6, fields=None):
    """An miMATRIX element (numeric double class 6, or a struct, class 2, of `fields`)."""
    body = element(e, 6, struct.pack(e + "II", cls, 0))
    body += element(e, 5, struct.pack(e + "%di" % len(dims), *dims))
    body += element(e, 1, name.encode())
    if cls == 6:
        body += element(e, 9, struct.pack(e + "%dd" % len(real), *real))
    else:
        n = 32
        body += element(e, 5, struct.pack(e + "i", n))
        body += element(e, 1, b"".join(f.encode().ljust(n, b"\0") for f, _ in fields))
        for _, value in fields:
            body += value
    return element(e, 14, body)


def hand_file(path, big):
    e = ">" if big else "<"
    text = b"MATLAB 5.0 MAT-file, Platform: GLNXA64, Created by: libmatio v1.5.17"
    hdr = text.ljust(116, b" ") + b"\0" * 8
    hdr += struct.pack(e + "H", 0x0100) + (b"MI" if big else b"IM")
    empty_field = struct.pack(e + "II", 14, 0)  # libmatio's empty field value
    fields = [
        ("SampFreq", matrix(e, "", [1, 1], [FS])),
        ("Comment", empty_field),
        ("Channel", matrix(e, "", [1, 1], [1.0])),
    ]
    body = matrix(e, "Data1", [1, 4], [9.0, 9.0, 9.0, 9.0])
    body += matrix(e, "Head_1", [1, 1], cls=2, fields=fields)
    body += matrix(e, "Data1", [len(DATA1), 1], list(DATA1))
    path.write_bytes(hdr + body)
    back = scipy.io.loadmat(io.BytesIO(path.read_bytes()), squeeze_me=True)
    assert np.array_equal(back["Data1"], DATA1), "the last Data1 is the recording"
    assert back["Head_1"]["SampFreq"].item() == FS
    assert back["Head_1"]["Comment"].item().size == 0


scipy_files()
hand_file(here / "mat_libmatio_like.mat", big=False)
hand_file(here / "mat_big_endian.mat", big=True)
