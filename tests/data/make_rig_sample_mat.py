"""Writes tests/data/rig_sample.mat from tests/data/rig_sample.csv with SciPy's MAT-file
writer (an independent writer, checked against the CSV by tests/cli.rs): the vibration and
the tach as vectors, the sample rate as a struct field (as some loggers store it), compressed.

    python3 tests/data/make_rig_sample_mat.py   (needs numpy and scipy)
"""

import pathlib

import numpy as np
import scipy.io

here = pathlib.Path(__file__).parent
d = np.loadtxt(here / "rig_sample.csv", delimiter=",", skiprows=1)
fs = 1.0 / np.mean(np.diff(d[:, 0]))
scipy.io.savemat(
    here / "rig_sample.mat",
    {"vib": d[:, 1], "tach": d[:, 2], "Head_1": {"SampFreq": fs, "Unit": "m/s^2"}},
    do_compression=True,
)
