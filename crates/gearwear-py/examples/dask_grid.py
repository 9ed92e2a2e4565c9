"""A dataset grid spread over a dask.distributed cluster, one shard a task.

Each task runs ``gw.dataset(..., shard=(i, n))``: the grid points i, i + n, i + 2n, … with
the labels and the seed they have in the whole grid, so the shards together are the records
of one local run, seed for seed (checked at the end). Here the cluster is a ``LocalCluster``
of two worker processes; on a real cluster give the scheduler's address instead,

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")

with gearwear (``pip install gearwear`` from this package) installed on every worker. A
shard's records travel back to the client as NumPy arrays; for a large grid write each
shard to a file on the workers (``np.savez``) and return its name instead.

Run after ``pip install ./crates/gearwear-py "dask[distributed]"``:
    python crates/gearwear-py/examples/dask_grid.py
"""

import numpy as np
from dask.distributed import Client, LocalCluster

import gearwear as gw

GRID = {"operating.pinion_torque": [60, 120, 180], "wear.coefficient": [1e-17, 4e-17]}
REVS = [0, 2e6]
SETTINGS = {"length_revs": 8, "fs": 10_000}


def shard(i: int, n: int) -> list:
    """The records of shard i of n (runs on a worker)."""
    s = gw.Scenario.preset("default").with_values({"numerics.analysis_revolutions": 4})
    return list(gw.dataset(s, GRID, revs=REVS, shard=(i, n), **SETTINGS))


def main() -> None:
    n = 3
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, Client(cluster) as client:
        futures = [client.submit(shard, i, n, pure=False) for i in range(n)]
        parts = client.gather(futures)
    records = sorted((r for p in parts for r in p), key=lambda r: (r["point"], r["revolutions"]))
    local = shard(0, 1)
    assert len(records) == len(local), (len(records), len(local))
    for a, b in zip(records, local):
        assert (a["point"], a["revolutions"]) == (b["point"], b["revolutions"])
        assert np.array_equal(a["vibration"], b["vibration"]), a["point"]
    print(f"{len(records)} records from {n} shards on the cluster, equal to the local run")
    for r in records:
        print(
            f"point {r['point']}  T {r['operating.pinion_torque']:4} N·m  k {r['wear.coefficient']:.0e}"
            f"  {r['revolutions']:8.0f} rev  wear {r['wear_depth_m'] * 1e6:6.2f} µm"
        )


if __name__ == "__main__":
    main()
