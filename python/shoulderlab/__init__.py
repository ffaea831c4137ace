"""ShoulderLab from Python: the Dickerson (2005) shoulder model — muscle forces, joint contact
forces, shoulder torques and effort — for one scenario, a posture, the reach envelope or a
study, with numpy results.

    >>> import shoulderlab as sl
    >>> r = sl.solve(sl.Scenario(azimuth=0, elevation=35, distance=85, load="25%"))
    >>> r.forces_n.shape            # frames × 38 elements [N]
    >>> r.summary["effort_eq7"]

The computations are the library's, as the ``shoulderlab`` command line runs them: the same
scenario gives the same numbers, bit for bit. The GIL is released while solving. See
docs/python.md for the guide.
"""

from ._native import (  # noqa: F401
    ELEMENT_NAMES,
    SUBJECT_PRESETS,
    Motion,
    Result,
    Scenario,
    ScenarioError,
    ShoulderLabError,
    __version__,
    envelope,
    merge,
    pose,
    reach,
    solve,
    study,
    study_conditions,
)

__all__ = [
    "ELEMENT_NAMES",
    "SUBJECT_PRESETS",
    "Motion",
    "Result",
    "Scenario",
    "ScenarioError",
    "ShoulderLabError",
    "envelope",
    "merge",
    "pose",
    "reach",
    "read_table",
    "solve",
    "study",
    "study_conditions",
]


def read_table(text):
    """A study table (the text ``study`` or ``merge`` returns, or a shard's) as a pandas
    DataFrame; a shard's first line (``# shoulderlab study part: …``) is skipped."""
    import io

    import pandas as pd

    return pd.read_csv(io.StringIO(text), comment="#")
