"""cmglab: steering laws and singularity indices of single-gimbal control moment gyros.

The Python face of the cmglab C++ library (J. Jin, "Suitability of Singularity Indices for
Steering Law Design of Control Moment Gyros", J. of the Korean Society for Aeronautical and
Space Sciences 42(12), 2014). Angles are radians, arrays are float64 NumPy arrays, and every
number equals what the `cmglab` program computes, bit for bit.

Quick start::

    import numpy as np, cmglab
    r = cmglab.evaluate_index("V3", np.radians([10, 55, 45, -10]))
    r.value, r.gradient, r.hessian            # float, (4,), (4, 4)

    law = cmglab.SteeringLaw("lee", index="V3", limiter_threshold=0.1)
    law.rates(np.zeros(4), [0.1, 0.0, 0.0])  # gimbal rates, (4,)

    run = cmglab.simulate_torque(law, duration=5.0)   # paper Sec. 4.2
    run.series["gamma"], run.stats["max_torque_error"]

    cmglab.run("experiments/torque_generation.toml", out="results", quick=True)

Bad input raises ValueError with the message the `cmglab` program prints.
"""

import os as _os
import tempfile as _tempfile

from ._cmglab import (
    DEFAULT_BETA_DEG,
    Array,
    IndexResult,
    ScenarioRun,
    SinusoidTorque,
    SpacecraftRun,
    StepResult,
    SteeringLaw,
    TorqueProfile,
    TorqueRun,
    __version__,
    array_names,
    backend_names,
    evaluate_index,
    experiment_kinds,
    index_names,
    index_values,
    law_names,
    run_scenario,
    simulate_spacecraft,
    simulate_torque,
)
from . import _cmglab

__all__ = [
    "Array",
    "DEFAULT_BETA_DEG",
    "IndexResult",
    "ScenarioRun",
    "SinusoidTorque",
    "SpacecraftRun",
    "StepResult",
    "SteeringLaw",
    "TorqueProfile",
    "TorqueRun",
    "array_names",
    "backend_names",
    "evaluate_index",
    "experiment_kinds",
    "index_names",
    "index_values",
    "law_names",
    "merge",
    "run",
    "run_scenario",
    "simulate_spacecraft",
    "simulate_torque",
    "sweep",
]

if hasattr(_cmglab, "classify"):
    from ._cmglab import classify  # noqa: F401  (the singularity analysis, when built)

    __all__.append("classify")
    for _name in ("SingularityClass", "Classification"):
        if hasattr(_cmglab, _name):
            globals()[_name] = getattr(_cmglab, _name)
            __all__.append(_name)


def _out_dir(out):
    if out is None:
        return _tempfile.mkdtemp(prefix="cmglab-")
    return _os.fspath(out)


def _report(d):
    import pathlib
    import warnings

    d = dict(d)
    d["dir"] = pathlib.Path(d["dir"])
    # Results whose accuracy the run could not vouch for (as the CLI's "warning:" lines).
    for w in d["warnings"]:
        warnings.warn("%s: %s" % (d["kind"], w), RuntimeWarning, stacklevel=3)
    return d


def run(path_to_toml, out=None, *, quick=False, plots=True, verbose=False):
    """Run one experiment file, as `cmglab run FILE --out OUT`.

    path_to_toml: an experiment TOML file (experiment = "index_comparison", "torque_generation",
    "spacecraft_control", "monte_carlo", ...). out: output directory (default: a new temporary
    directory); the results go to OUT/<experiment>/, which appears whole or not at all.
    quick: reduced horizons (smoke test). plots: draw the figures (needs matplotlib).
    verbose: progress lines on stderr. The GIL is released while it runs.

    Returns a dict: kind (str), dir (pathlib.Path of OUT/<experiment>), notes (list of str),
    warnings (list of str: results whose accuracy the run could not vouch for, e.g. a servo run
    whose error control failed; each is also issued as a RuntimeWarning).
    Raises ValueError for a bad file (message "FILE:LINE:COL: key '...': ..." as the CLI prints).
    """
    return _report(_cmglab._run(_os.fspath(path_to_toml), _out_dir(out), quick, plots, verbose))


def sweep(path_to_toml, out=None, *, threads=0, shard=None, quick=False, plots=True,
          verbose=False):
    """Run a Monte Carlo experiment (experiment = "monte_carlo"), as `cmglab sweep`.

    threads: worker threads (0 = all cores); results do not depend on it. shard: "i/n" or
    (i, n) to run only shard i of n (runs r with r mod n + 1 = i) into
    OUT/monte_carlo_shard_<i>_of_<n>/; combine the shards with merge(). Other arguments as run().
    Returns a dict like run(). Raises ValueError for bad input.
    """
    if isinstance(shard, tuple):
        shard = "%d/%d" % shard
    return _report(_cmglab._sweep(_os.fspath(path_to_toml), _out_dir(out), threads, shard,
                                  quick, plots, verbose))


def merge(shard_dirs, out=None, *, plots=True, verbose=False):
    """Merge the shard folders written by sweep(..., shard=...) into OUT/monte_carlo/, byte for
    byte what one process writes (as `cmglab merge`). Returns a dict like run()."""
    return _report(_cmglab._merge([_os.fspath(d) for d in shard_dirs], _out_dir(out), plots,
                                  verbose))
