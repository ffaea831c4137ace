"""The Python package against the command line: the same scenario gives the same numbers bit
for bit (frames CSV, summary JSON, pose report, envelope and study tables), errors carry the
command line's message, motion from numpy arrays equals motion from a file, the GIL is
released while solving."""

import csv
import json
import math
import threading

import numpy as np
import pytest

import shoulderlab as sl

# One scenario, on the command line and in Python.
ARGS = [
    "--azimuth", "45", "--elevation", "35", "--distance", "85",
    "--load", "25%", "--theta", "0.8", "--hand-force=0,-10,0",
]


def scenario():
    return sl.Scenario(
        azimuth=45, elevation=35, distance=85, load="25%", theta=0.8,
        hand_force=(0, -10, 0),
    )


def read_frames_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def cells(rows, key):
    """A column of the frames CSV as floats, NaN for an empty cell (a frame not solved)."""
    return np.array([float(r[key]) if r[key] != "" else math.nan for r in rows])


def same_bits(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    both_nan = np.isnan(a) & np.isnan(b)
    diff = ~both_nan & (a != b)
    assert not diff.any(), f"{diff.sum()} values differ, first at {np.argwhere(diff)[0]}"


def test_solve_equals_the_command_line_bit_for_bit(cli, tmp_path):
    cli(["run", *ARGS, "--out", tmp_path / "cli"])
    r = sl.solve(scenario())
    rows = read_frames_csv(tmp_path / "cli" / "frames.csv")
    assert len(rows) == len(r) == r.time.shape[0]
    stems = [f"{i + 1:02d}" for i in range(38)]
    header = list(rows[0].keys())
    force_cols = [h for h in header if h.startswith("force_n_")]
    nmfp_cols = [h for h in header if h.startswith("nmfp_pct_")]
    assert [c[8:10] for c in force_cols] == stems
    same_bits(cells(rows, "time_s"), r.time)
    same_bits(np.column_stack([cells(rows, c) for c in force_cols]), r.forces_n)
    # The CSV has nMFP in percent: 100 × the fraction, the same multiplication.
    same_bits(np.column_stack([cells(rows, c) for c in nmfp_cols]), 100.0 * r.nmfp)
    same_bits(cells(rows, "shoulder_torque_nm"), r.shoulder_torque_nm)
    same_bits(cells(rows, "static_shoulder_torque_nm"), r.static_shoulder_torque_nm)
    for joint, arr in (("gh", r.gh_contact_n), ("ac", r.ac_contact_n), ("sc", r.sc_contact_n)):
        assert arr.shape == (len(r), 3)
        same_bits(
            np.column_stack([cells(rows, f"{joint}_contact_{a}_n") for a in "xyz"]), arr
        )
    assert [row["status"] for row in rows] == r.status
    assert r.forces_n.shape == (len(r), 38)
    assert r.element_names[0] == sl.ELEMENT_NAMES[0] and len(r.element_names) == 38
    assert list(r.element_numbers) == list(range(1, 39))
    # The summary as the command line writes it.
    with open(tmp_path / "cli" / "summary.json") as f:
        doc = json.load(f)
    assert r.summary == doc["summary"]
    assert r.summary_json() == doc
    # And the files themselves, byte for byte.
    r.write(tmp_path / "py")
    for name in ("frames.csv", "summary.json", "summary.csv", "forces.sto"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    with pytest.raises(sl.ShoulderLabError, match="exists; pass --force"):
        r.write(tmp_path / "py")
    r.write(tmp_path / "py", force=True)


def test_validation_errors_carry_the_command_lines_message(cli):
    cases = [
        (dict(theta=1.5), ["--theta", "1.5"]),
        (dict(objective="quartic"), ["--objective", "quartic"]),
        (dict(disable=[39]), ["--disable", "39"]),
        (dict(load="-1kg"), ["--load=-1kg"]),
    ]
    base = ["run", "--azimuth", "0", "--elevation", "35", "--distance", "85"]
    for kwargs, args in cases:
        with pytest.raises(sl.ScenarioError) as e:
            sl.Scenario(**kwargs)
        out = cli([*base, *args], check=False)
        assert out.returncode == 2
        assert str(e.value) and str(e.value) in out.stderr, (str(e.value), out.stderr)
    with pytest.raises(sl.ScenarioError, match="unknown subject"):
        sl.Scenario(subject="giant")
    assert isinstance(sl.ScenarioError("x"), ValueError)


def test_a_scenario_round_trips_through_its_file_and_the_summary_json(cli, tmp_path):
    s = scenario().replace(disable=[24, 25], objective="squared-force")
    s.to_file(tmp_path / "s.json")
    assert sl.Scenario.from_file(tmp_path / "s.json") == s
    with pytest.raises(sl.ShoulderLabError, match="exists"):
        s.to_file(tmp_path / "s.json")
    s.to_file(tmp_path / "s.toml")
    assert sl.Scenario.from_file(tmp_path / "s.toml") == s

    assert sl.Scenario.from_dict(s.to_dict()) == s
    assert s.disabled == [24, 25]
    assert s.command_line.startswith("shoulderlab run --azimuth 45")
    cli(["run", *ARGS, "--out", tmp_path / "cli"])
    from_summary = sl.Scenario.from_file(tmp_path / "cli" / "summary.json")
    assert from_summary == scenario().replace(load="25%")
    bad = tmp_path / "bad.json"
    bad.write_text('{"theta": 3.0}')
    with pytest.raises(sl.ScenarioError, match="bad.json"):
        sl.Scenario.from_file(bad)


def test_motion_from_numpy_arrays_equals_the_same_motion_from_a_file(cli, tmp_path):
    trc = tmp_path / "reach.trc"
    cli(["reach", "--azimuth", "0", "--elevation", "35", "--distance", "85", "--out", trc])
    cli(["run", trc, "--load", "2kg", "--out", tmp_path / "cli"])
    from_file = sl.Motion.from_file(trc)
    by_path = sl.solve(sl.Scenario(motion=str(trc), load=2.0))
    rows = read_frames_csv(tmp_path / "cli" / "frames.csv")
    force_cols = [h for h in rows[0] if h.startswith("force_n_")]
    same_bits(np.column_stack([cells(rows, c) for c in force_cols]), by_path.forces_n)
    # kineticstoolkit holds points as [frames × 4] (homogeneous), time first.
    markers = {
        name: np.column_stack([xyz, np.ones(len(xyz))])
        for name, xyz in from_file.landmarks.items()
    }
    arrays = sl.Motion.from_arrays(from_file.time, markers, rate_hz=from_file.sample_rate_hz)
    assert len(arrays) == len(from_file)
    by_arrays = sl.solve(sl.Scenario(motion=arrays, load=2.0))
    same_bits(by_arrays.forces_n, by_path.forces_n)
    same_bits(by_arrays.gh_contact_n, by_path.gh_contact_n)
    # In millimetres, with a gap of two samples (filled, reported).
    mm = {name: 1000.0 * xyz for name, xyz in from_file.landmarks.items()}
    mm["IJ"] = mm["IJ"].copy()
    mm["IJ"][10:12] = np.nan
    gappy = sl.Motion.from_arrays(from_file.time, mm, unit="mm")
    assert gappy.gaps, "the gap is reported"
    with pytest.raises(sl.ScenarioError, match="marker IJ has shape"):
        sl.Motion.from_arrays(from_file.time, {"IJ": np.zeros((3, 3))})
    with pytest.raises(sl.ShoulderLabError, match="arrays"):
        sl.Motion.from_arrays(from_file.time, {"IJ": mm["IJ"]}, unit="mm")
    with pytest.raises(sl.ShoulderLabError, match="nothing.trc"):
        sl.Motion.from_file(tmp_path / "nothing.trc")


def test_pose_envelope_and_reach_equal_the_command_line(cli, tmp_path):
    out = cli(["pose", "--plane", "60", "--arm-elevation", "70", "--elbow", "30",
               "--load", "2kg", "--theta", "0.9", "--json"])
    p = sl.pose(plane=60, elevation=70, elbow=30, load="2kg", theta=0.9)
    assert p.report == json.loads(out.stdout)
    assert p.forces_n.shape[1] == 38 and p.solved.all()
    grid = dict(azimuth="0:90:45", elevation="0:35:35", distance="60:90:30")
    cli(["envelope", "--load", "1kg", "--azimuth", grid["azimuth"], "--elevation",
         grid["elevation"], "--distance", grid["distance"], "--out", tmp_path / "env.csv"])
    env = sl.envelope(sl.Scenario(load="1kg"), **grid)
    assert env["table"] == (tmp_path / "env.csv").read_text()
    assert env["dims"] == [3, 2, 2] and env["effort_eq7"].shape == (12,)
    assert env["target_point"].shape == (12, 3)
    trc = tmp_path / "reach.trc"
    cli(["reach", "--azimuth", "0", "--elevation", "35", "--distance", "85", "--out", trc])
    syn = sl.reach(sl.Scenario(azimuth=0, elevation=35, distance=85))
    from_file = sl.Motion.from_file(trc)
    assert len(syn["motion"]) == len(from_file)
    # The TRC file rounds the coordinates; within its precision they are the same landmarks.
    for name, xyz in from_file.landmarks.items():
        np.testing.assert_allclose(syn["motion"].landmarks[name], xyz, atol=1e-5)
    assert syn["d_max_m"] > 0.5


def test_pose_gives_percent_capable_per_sex_as_the_command_line(cli):
    out = cli(["pose", "--arm-elevation", "90", "--elbow", "0", "--load", "4kg",
               "--population", "30", "--seed", "7", "--json"])
    p = sl.pose(elevation=90, elbow=0, load="4kg", population=30, seed=7)
    c = p.capable
    assert c == {
        sex: {k: v for k, v in share.items()}
        for sex, share in json.loads(out.stdout)["static_hold"]["capable"].items()
        if sex in ("female", "male")
    } | {"population": {"n": 30, "seed": 7}}
    for sex in ("female", "male"):
        share = c[sex]
        assert share["subjects"] + share["excluded"] == 30
        assert 0 <= share["capable"] <= share["subjects"]
        assert share["percent"] == pytest.approx(100 * share["capable"] / share["subjects"])
    # A heavier load at the straight arm held out: no more people can hold it.
    heavier = sl.pose(elevation=90, elbow=0, load="10kg", population=30, seed=7).capable
    assert heavier["female"]["capable"] <= c["female"]["capable"]
    assert heavier["male"]["capable"] <= c["male"]["capable"]
    assert heavier["female"]["percent"] < 100
    assert sl.pose(elevation=90, population=0).capable is None
    assert sl.solve(scenario()).capable is None


def test_to_dataframe_has_the_frames_columns():
    pd = pytest.importorskip("pandas")
    r = sl.solve(scenario())
    df = r.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == len(r)
    assert sum(c.startswith("force_n_") for c in df.columns) == 38
    np.testing.assert_array_equal(df["time_s"].to_numpy(), r.time)
    col = next(c for c in df.columns if c.startswith("nmfp_24_"))
    np.testing.assert_array_equal(df[col].to_numpy(), r.nmfp[:, 23])


def test_the_gil_is_released_while_solving():
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        s = sl.Scenario(azimuth=90, elevation=70, distance=90, load="50%")
        before = count[0]
        sl.solve(s)
        during = count[0] - before
    finally:
        stop.set()
        t.join()
    # Holding the GIL, the solve would leave the counting thread no step to take.
    assert during > 1000, during


def test_a_study_split_into_shards_merges_into_the_command_lines_table(cli, tmp_path):
    cli(["study", "--out", tmp_path / "whole.csv"])
    whole = (tmp_path / "whole.csv").read_text()
    assert sl.study() == whole
    parts = [sl.study(shard=(k, 3)) for k in range(3)]
    assert parts[0].startswith("# shoulderlab study part: shard 0/3 of 78 conditions")
    assert sl.merge(parts[::-1]) == whole
    with pytest.raises(sl.ScenarioError, match="missing"):
        sl.merge(parts[:2])
    with pytest.raises(sl.ScenarioError, match="K runs from 0 to 2"):
        sl.study(shard="3/3")
    df = sl.read_table(parts[1])
    assert len(df) == 26
    assert sl.study_conditions(2, 3) == 2 * 78 * 3
