"""Writes tests/data/rig_sample_v73.mat, the record of tests/data/rig_sample.csv as a MATLAB
v7.3 MAT-file (HDF5 with MATLAB's 512-byte userblock) by h5py, an independent writer: the
vibration and the tach as 1×N double datasets (stored N×1, MATLAB's column-major dimensions
reversed), the sample rate as a field of the struct Head_1 (a group), each with its
MATLAB_class attribute, as MATLAB's `save -v7.3` lays them out.

    python3 tests/data/make_rig_sample_v73_mat.py   (needs numpy and h5py)
"""

import pathlib

import h5py
import numpy as np

here = pathlib.Path(__file__).parent
d = np.loadtxt(here / "rig_sample.csv", delimiter=",", skiprows=1)
fs = 1.0 / np.mean(np.diff(d[:, 0]))
path = here / "rig_sample_v73.mat"
with h5py.File(path, "w", userblock_size=512) as f:
    for name, x in (("vib", d[:, 1]), ("tach", d[:, 2])):
        ds = f.create_dataset(name, data=x.reshape(-1, 1))
        ds.attrs["MATLAB_class"] = np.bytes_("double")
    g = f.create_group("Head_1")
    g.attrs["MATLAB_class"] = np.bytes_("struct")
    ds = g.create_dataset("SampFreq", data=np.array([[fs]]))
    ds.attrs["MATLAB_class"] = np.bytes_("double")
header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Thu Dec 24 00:00:00 2026 HDF5 schema 1.00 ."
block = bytearray(header.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02IM")
block += b"\x00" * (512 - len(block))
with open(path, "r+b") as f:
    f.write(bytes(block))
