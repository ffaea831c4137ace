"""A ShoulderLab study over Dask (examples/dask/README.md): one task per chunk of conditions
(the study's shards: chunk K of N is the conditions K, K+N, K+2N, …), each solved through the
Python API on a worker, the chunks gathered and merged into the study's table — the same table,
byte for byte, as one process writes (`shoulderlab.study()` or `shoulderlab study`).

    python study_dask.py --local-workers 2 --chunks 8 --out study.csv
    python study_dask.py --scheduler tcp://scheduler-host:8786 --chunks 64 \
        --population 1000 --seed 1 --out study.csv
"""

import argparse
import sys
import time

import shoulderlab as sl


def run_chunk(k, n, study_kwargs, threads):
    """One task: chunk k of n of the study; returns (part table, conditions, seconds)."""
    started = time.perf_counter()
    part = sl.study(shard=(k, n), threads=threads, **study_kwargs)
    rows = part.count("\n") - 2
    return part, rows, time.perf_counter() - started


def dask_study(client, chunks, study_kwargs, threads=1):
    """The study's table, computed as `chunks` Dask tasks on `client`'s workers, and the
    (conditions, seconds) of each task."""
    futures = [
        client.submit(run_chunk, k, chunks, study_kwargs, threads, pure=False, key=f"shoulderlab-chunk-{k}-of-{chunks}")
        for k in range(chunks)
    ]
    results = client.gather(futures)
    table = sl.merge([(f"chunk {k}/{chunks}", part) for k, (part, _, _) in enumerate(results)])
    return table, [(rows, secs) for _, rows, secs in results]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    where.add_argument("--local-workers", type=int, default=2, help="a LocalCluster of this many workers (default 2)")
    ap.add_argument("--threads", type=int, default=1, help="solver threads per task (default 1: one task per core)")
    ap.add_argument("--chunks", type=int, default=8, help="tasks, each a chunk of the conditions")
    ap.add_argument("--subjects", default="male-mean", help="subject presets, comma-separated")
    ap.add_argument("--theta", default="1.0", help="stability multipliers, comma-separated")
    ap.add_argument("--population", type=int, help="sample this many subjects (with --seed)")
    ap.add_argument("--seed", type=int, help="the population sample's seed")
    ap.add_argument("--out", required=True, help="the study table (CSV)")
    ap.add_argument("--force", action="store_true", help="replace an existing table")
    a = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    kwargs = dict(theta=[float(t) for t in a.theta.split(",")])
    if a.population is not None:
        kwargs.update(population=a.population, seed=a.seed)
    else:
        kwargs.update(subjects=a.subjects.split(","))
    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=a.local_workers, threads_per_worker=a.threads, processes=True)
        client = Client(cluster)
    try:
        started = time.perf_counter()
        table, tasks = dask_study(client, a.chunks, kwargs, a.threads)
        wall = time.perf_counter() - started
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    with open(a.out, "w" if a.force else "x") as f:
        f.write(table)
    conditions = sum(r for r, _ in tasks)
    busy = sum(s for _, s in tasks)
    print(
        f"{conditions} conditions in {len(tasks)} tasks, {wall:.1f} s wall; per task "
        f"{busy / len(tasks):.2f} s, {conditions / (busy * a.threads):.2f} conditions/s per core "
        f"({a.threads} thread(s) a task); wrote {a.out}",
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()
