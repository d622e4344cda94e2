"""A sweep on Dask: Table 1's three conditions × 4 seeds, one Dask task a run.

    python examples/sweep_dask.py [--steps 300] [--out runs/sweep-dask]

Here the cluster is a LocalCluster of two worker processes. On an HPC
cluster, make the cluster with dask-jobqueue instead (the workers must see
--out, e.g. on a shared file system), and nothing else changes:

    from dask_jobqueue import SLURMCluster      # or PBSCluster, SGECluster
    cluster = SLURMCluster(cores=1, memory="2GB", walltime="01:00:00")
    cluster.scale(jobs=50)

Rerun with --resume after a stop: finished runs are kept.
"""

import argparse

import polars as pl
from distributed import Client, LocalCluster

import marsim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--out", default="runs/sweep-dask")
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args()

    experiment = {
        "steps": args.steps,
        "record_every": 50,
        "seeds": [1, 2, 3, 4],
        "grid": {"preset": ["1", "2", "3"]},
    }
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        r = marsim.sweep(experiment, client=client, out=args.out, resume=args.resume)
    # One row per run: its seed, the swept preset and the final outcome.
    by_preset = r.summary.group_by("preset", maintain_order=True).agg(
        pl.len().alias("runs"), pl.col("map_rate").mean().alias("mean_final_map_rate")
    )
    print(by_preset)
    print(f"wrote {r.out}")


if __name__ == "__main__":
    main()
