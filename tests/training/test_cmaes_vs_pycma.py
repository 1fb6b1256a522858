"""Our C++ CMA-ES (wasm/src/cmaes.cc) against pycma, the implementation its
author maintains: evaluations to reach a fixed target on standard functions
in 10 and 51 dimensions, same start (x0 = 1, or 0 for Rosenbrock; sigma0 =
0.5) and default population. Ours has no active covariance update, so it is
held to pycma with CMA_active=False ("plain"); pycma's default (active) is
reported beside it.
"""
import json
import subprocess
from pathlib import Path
from statistics import median

import cma
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
NATIVE = ROOT / ".cache/build/native/mocon_native"
TARGET = 1e-8
# pycma's 51-D runs take about a minute each here (its per-generation
# overhead in Python): two seeds in 10-D, one in 51-D.
SEEDS = {10: [1, 2], 51: [1]}


def sphere(x):
    return float(np.sum(x**2))


def ellipsoid(x):
    n = len(x)
    return float(np.sum(1e6 ** (np.arange(n) / (n - 1)) * x**2))


def rosenbrock(x):
    return float(np.sum(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2))


FUNCTIONS = {"sphere": (sphere, 1.0), "ellipsoid": (ellipsoid, 1.0), "rosenbrock": (rosenbrock, 0.0)}


def pycma_evaluations(name, n, seed, active):
    f, x0 = FUNCTIONS[name]
    es = cma.CMAEvolutionStrategy(
        n * [x0], 0.5, {"seed": seed, "ftarget": TARGET, "verbose": -9, "CMA_active": active, "maxfevals": 2e6}
    )
    es.optimize(f)
    assert es.result.fbest < TARGET, f"pycma did not reach {TARGET} on {name} {n}-D"
    return es.result.evaluations


def our_evaluations(name, n, seed):
    out = subprocess.run([str(NATIVE), "cmaes", name, str(n), str(seed), str(TARGET)], check=True, capture_output=True, text=True)
    r = json.loads(out.stdout)
    assert r["best"] < TARGET, f"ours did not reach {TARGET} on {name} {n}-D: {r}"
    return r["evaluations"]


@pytest.mark.parametrize("n", [10, 51])
@pytest.mark.parametrize("name", ["sphere", "ellipsoid", "rosenbrock"])
def test_same_order_of_evaluations_as_pycma(name, n):
    ours = median(our_evaluations(name, n, s) for s in SEEDS[n])
    plain = median(pycma_evaluations(name, n, s, active=False) for s in SEEDS[n])
    print(f"{name} {n}-D to {TARGET}: ours {ours:.0f}, pycma (CMA_active=False) {plain:.0f}")
    assert 0.5 <= ours / plain <= 2.0


@pytest.mark.parametrize("name", ["sphere", "ellipsoid", "rosenbrock"])
def test_pycma_default_active_update_is_faster_but_same_order(name):
    """pycma's default adds the active (negative) covariance update; ours does
    not. Measured in 10-D, the ratio documents what that costs us."""
    ours = our_evaluations(name, 10, 1)
    active = pycma_evaluations(name, 10, 1, active=True)
    print(f"{name} 10-D: ours {ours}, pycma default (active) {active}")
    assert 0.5 <= ours / active <= 2.5


def test_bad_function_name_is_refused():
    r = subprocess.run([str(NATIVE), "cmaes", "nonsense", "10", "1", "1e-8"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "usage" in r.stderr
