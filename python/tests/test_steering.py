"""SteeringLaw equals `cmglab steer` bit for bit; the rates deliver the torque; diagnostics."""
import numpy as np
import pytest

import cmglab
from conftest import angles, number

CASES = [
    ("pinv", {}, []),
    ("lee", {"index": "V3"}, ["--index", "V3"]),
    ("lee", {"index": "V1", "hessian": "exact", "limiter_threshold": 0.1},
     ["--index", "V1", "--hessian", "exact", "--th", "0.1"]),
    ("lee", {"index": "V2", "c": 0.01, "rho": 0.5}, ["--index", "V2", "--c", "0.01", "--rho", "0.5"]),
    ("sr", {}, []),
    ("gsr", {}, []),
    ("sda", {}, []),
    ("lg", {}, []),
    ("pinv", {"rate_limit": 0.2}, ["--rate-limit", "0.2"]),
]


@pytest.mark.parametrize("law,kwargs,flags", CASES)
def test_rates_equal_cli(cli_json, law, kwargs, flags):
    rng = np.random.default_rng(42)
    obj = cmglab.SteeringLaw(law, **kwargs)
    for _ in range(3):
        gamma = rng.uniform(-np.pi, np.pi, 4)
        u = rng.uniform(-1, 1, 3)
        t = float(rng.uniform(0, 10))
        j = cli_json("steer", "--law", law, angles(gamma),
                     "--torque=" + ",".join(repr(float(x)) for x in u), "--time", repr(t), *flags)
        s = obj.step(gamma, u, t)
        assert np.array_equal(s.rates, [number(x) for x in j["gimbal_rates"]])
        assert np.array_equal(s.torque, [number(x) for x in j["torque"]])
        assert s.index_value == number(j["index_value"])
        assert s.condition_number == number(j["condition_number"])
        for k, v in j["diagnostics"].items():
            assert s.diagnostics[k] == (number(v) if isinstance(v, (int, float, str))
                                        and not isinstance(v, bool) else v), k
        assert np.array_equal(obj.rates(gamma, u, t), s.rates)


def test_rates_deliver_the_torque():
    # Independent check: F(gamma) rates = u with F built here from the array's axes (eq. 3).
    law = cmglab.SteeringLaw("lee", index="V3", array="pyramid6")
    arr = law.array
    gamma = np.random.default_rng(1).uniform(-1, 1, 6)
    u = np.array([0.2, -0.4, 0.1])
    F = (np.cos(gamma)[:, None] * arr.torque_directions
         - np.sin(gamma)[:, None] * arr.momentum_directions).T
    rates = law.rates(gamma, u)
    assert rates.shape == (6,) and rates.dtype == np.float64
    assert np.allclose(F @ rates, u, atol=1e-12)
    # pinv is the minimum-norm solution F^T (F F^T)^-1 u.
    pinv = cmglab.SteeringLaw("pinv", array="pyramid6").rates(gamma, u)
    assert np.allclose(pinv, F.T @ np.linalg.solve(F @ F.T, u), atol=1e-12)


def test_from_case_matches_keywords():
    gamma, u = np.radians([10, 55, 45, -10]), [0.3, -0.2, 0.5]
    a = cmglab.SteeringLaw.from_case("lee-V2-exact-th0.1")
    b = cmglab.SteeringLaw("lee", index="V2", hessian="exact", limiter_threshold=0.1)
    assert np.array_equal(a.rates(gamma, u), b.rates(gamma, u))
    assert a.options["limiter_threshold"] == 0.1 and a.options["hessian"] == "exact"


def test_law_options_and_W():
    gamma, u = np.radians([10, 55, 45, -10]), [0.3, -0.2, 0.5]
    w = np.array([1.0, 2.0, 3.0, 4.0])
    a = cmglab.SteeringLaw("lee", W=w).rates(gamma, u)
    b = cmglab.SteeringLaw("lee", W=np.diag(w)).rates(gamma, u)
    c = cmglab.SteeringLaw("lee").rates(gamma, u)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert set(cmglab.law_names()) >= {"pinv", "lee", "sr", "gsr", "sda", "lg"}
    assert cmglab.backend_names()[0] == "analytic"


@pytest.mark.parametrize("backend", [b for b in cmglab.backend_names() if b != "analytic"])
def test_solver_backends_report_solver(backend):
    s = cmglab.SteeringLaw("lee", index="V3", backend=backend).step(
        np.radians([10, 55, 45, -10]), [0.3, -0.2, 0.5])
    assert s.diagnostics["solver"]["backend"] == backend
    assert s.diagnostics["solver"]["constraint_residual"] < 1e-8


def test_law_parameter_keywords():
    # A parameter the law declares (docs/steering.md#law-parameters) is a keyword of SteeringLaw
    # and of from_case; an out-of-range value is the library's ValueError naming it.
    gamma, u = np.radians([-90, 180, 90, 0]), [-1.0, 0, 0]
    default = cmglab.SteeringLaw("dsea").rates(gamma, u)
    slower = cmglab.SteeringLaw("dsea", d0=1.5).rates(gamma, u)
    assert not np.array_equal(default, slower)
    assert np.array_equal(cmglab.SteeringLaw.from_case("dsea", d0=1.5).rates(gamma, u), slower)
    with pytest.raises(ValueError, match=r"dsea\.d0 = -1 is outside \[0, inf\]"):
        cmglab.SteeringLaw("dsea", d0=-1)
    with pytest.raises(ValueError, match="unknown law option 'd0'"):
        cmglab.SteeringLaw("pinv", d0=1)
