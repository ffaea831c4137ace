"""The worked examples: the Dask study on a LocalCluster of 2 workers gives the single-process
table byte for byte; the Slurm job array's scripts, run as the array's tasks would be, give the
unsharded table after their merge."""

import importlib.util
import os
import subprocess

import pytest

import shoulderlab as sl

from conftest import ROOT, _cli_path


def load_example():
    path = ROOT / "examples" / "dask" / "study_dask.py"
    spec = importlib.util.spec_from_file_location("study_dask", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_dask_on_a_local_cluster_of_two_workers_equals_one_process():
    distributed = pytest.importorskip("dask.distributed")
    ex = load_example()
    kwargs = dict(subjects=["male-mean"], theta=[1.0])
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        table, tasks = ex.dask_study(client, 6, kwargs, threads=1)
    assert len(tasks) == 6 and sum(r for r, _ in tasks) == 78
    assert table == sl.study(**kwargs)


def test_the_slurm_array_scripts_shard_and_merge(cli, tmp_path):
    slurm = ROOT / "examples" / "slurm"
    env = dict(
        os.environ,
        SHOULDERLAB=str(_cli_path()),
        SHARDS="3",
        PARTS=str(tmp_path / "parts"),
        OUT=str(tmp_path / "study.csv"),
        STUDY_ARGS="--theta 1",
    )
    for k in range(3):
        subprocess.run(
            ["bash", slurm / "study-shard.sbatch"],
            env=dict(env, SLURM_ARRAY_TASK_ID=str(k), SLURM_CPUS_PER_TASK="1"),
            check=True,
            capture_output=True,
        )
    subprocess.run(["bash", slurm / "merge.sbatch"], env=env, check=True, capture_output=True)
    cli(["study", "--theta", "1", "--out", tmp_path / "whole.csv"])
    assert (tmp_path / "study.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
