"""An episode file's control streams against the log CSV of the same run: every demo's
control/<column> holds the log's rows of its ticks, value for value, under the CSV's names.

usage: check_control_against_log.py EPISODES.hdf5 LOG.csv

Prints the rows compared and "ok"; an assertion error (exit 1) says what differs.
"""
import sys

import h5py
import numpy as np

episodes, log_path = sys.argv[1], sys.argv[2]
with open(log_path) as f:
    header = f.readline().strip().split(",")
log = np.loadtxt(log_path, delimiter=",", skiprows=1, ndmin=2)
log_ticks = log[:, header.index("tick")].astype(np.uint64)
assert np.array_equal(log_ticks, np.arange(len(log), dtype=np.uint64)), "the log lost rows"
rows = 0
with h5py.File(episodes, "r") as f:
    for name, demo in f["data"].items():
        control = demo["control"]
        assert control.attrs["columns"].split(",") == header, control.attrs["columns"]
        tick = control["tick"][()]
        at = np.searchsorted(log_ticks, tick)
        assert np.array_equal(log_ticks[at], tick), f"{name}: ticks the log does not have"
        for i, column in enumerate(header):
            # The CSV prints each number in its shortest exact form: equal, not close.
            assert np.array_equal(control[column][()].astype(np.float64), log[at, i]), \
                f"{name}/control/{column} differs from the log's column"
        rows += len(tick)
        print(f"{name}: {len(tick)} control rows equal the log's (ticks {tick[0]}..{tick[-1]})")
assert rows > 0, "no control rows"
print("ok")
