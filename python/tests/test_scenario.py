"""run_scenario: the library's scenario engine from Python. The same engine as simulate_torque and
simulate_spacecraft (final angles bit for bit), an attitude slew under a rate limit, series
shapes, and one clear ValueError per bad input, naming the field."""
import math

import numpy as np
import pytest

import cmglab


def test_gimbal_kinematics_equals_simulate_torque():
    run = cmglab.run_scenario("gimbal_kinematics", law="lee-V3", duration=1)
    ref = cmglab.simulate_torque(cmglab.SteeringLaw.from_case("lee-V3"), duration=1)
    assert run.plant == "gimbal_kinematics"
    assert np.array_equal(run.summary["final_gamma"], ref.stats["final_gamma"])
    for key in ("steps", "max_torque_error", "rms_torque_error", "fallback_steps"):
        assert run.summary[key] == ref.stats[key], key
    assert run.summary["steps"] == 1000
    assert run.summary["horizon"] == pytest.approx(1.0, abs=1e-12)
    assert run.summary["momentum_drift"] is None
    # A SteeringLaw handle runs the same law: the same bits.
    handle = cmglab.run_scenario("gimbal_kinematics", law=cmglab.SteeringLaw("lee", index="V3"),
                                 duration=1)
    assert np.array_equal(handle.summary["final_gamma"], ref.stats["final_gamma"])


def test_gimbal_kinematics_on_six_cmgs_with_gamma0_and_command():
    gamma0 = np.radians([10, -20, 30, 0, 5, 45])
    command = cmglab.SinusoidTorque(amplitude=[0.5, 0.2, 0.1])
    law = cmglab.SteeringLaw.from_case("lee-V2-th0.1", array="pyramid6")
    ref = cmglab.simulate_torque(law, gamma0, torque=command, duration=0.5)
    run = cmglab.run_scenario("gimbal_kinematics", array="pyramid6", gamma0=gamma0,
                              law="lee-V2-th0.1", command=command, duration=0.5, stride=10)
    assert np.array_equal(run.summary["final_gamma"], ref.stats["final_gamma"])
    assert run.summary["max_torque_error"] == ref.stats["max_torque_error"]
    # stride 10: one row every 10 steps, the sampled angles those of simulate_torque.
    assert run.series["gamma"].shape == (50, 6)
    assert np.array_equal(run.series["gamma"], ref.series["gamma"])
    assert np.array_equal(run.series["t"], ref.series["t"])


def test_gimbal_kinematics_torque_recurrence():
    # The command's sines by TorqueProfile::Sequence: within ~1e-13 of libm per step, so a smooth
    # run (sr) ends within 1e-9 of the libm run, but not on the same bits.
    command = cmglab.SinusoidTorque(amplitude=[0.5, 0.3, 0.4])
    a = cmglab.run_scenario("gimbal_kinematics", law="sr", command=command, duration=2)
    b = cmglab.run_scenario("gimbal_kinematics", law="sr", command=command, duration=2,
                            plant_options={"torque_recurrence": True})
    assert np.allclose(a.summary["final_gamma"], b.summary["final_gamma"], rtol=0, atol=1e-9)
    assert not np.array_equal(a.summary["final_gamma"], b.summary["final_gamma"])
    off = cmglab.run_scenario("gimbal_kinematics", law="sr", command=command, duration=2,
                              plant_options={"torque_recurrence": False})
    assert np.array_equal(a.summary["final_gamma"], off.summary["final_gamma"])
    with pytest.raises(ValueError) as e:
        cmglab.run_scenario("gimbal_kinematics", plant_options={"torque_recurrence": 1})
    assert "plant_options['torque_recurrence']: wrong type" in str(e.value)


def test_rate_loop_equals_simulate_spacecraft():
    run = cmglab.run_scenario("rate_loop", law="pinv", duration=20)
    ref = cmglab.simulate_spacecraft(cmglab.SteeringLaw("pinv"), np.zeros(4), duration=20)
    assert run.plant == "rate_loop"
    assert run.summary["steps"] == ref.stats["steps"] == 200
    assert np.array_equal(run.summary["final_gamma"], ref.stats["final_gamma"])
    assert run.summary["momentum_drift"] == ref.stats["momentum_drift"]
    # Rows at t_k, k = 0..steps (stage-1 values), as simulate_spacecraft's series.
    assert np.array_equal(run.series["t"], ref.series["t"])
    assert np.array_equal(run.series["gamma"], ref.series["gamma"])
    # Torque error in units of I_wh Omega per second (Table 1: 0.13 * 600).
    assert np.allclose(run.series["torque_error"], ref.series["torque_error"] / (0.13 * 600),
                       rtol=1e-15, atol=0)


def test_rate_loop_omega0_changes_the_run():
    a = cmglab.run_scenario("rate_loop", law="pinv", duration=5)
    b = cmglab.run_scenario("rate_loop", law="pinv", duration=5, omega0=[0, 0, 0])
    ref = cmglab.simulate_spacecraft(cmglab.SteeringLaw("pinv"), np.zeros(4), duration=5,
                                     omega0=[0, 0, 0])
    assert not np.array_equal(a.summary["final_gamma"], b.summary["final_gamma"])
    assert np.array_equal(b.summary["final_gamma"], ref.stats["final_gamma"])


def test_attitude_slew_converges_under_the_rate_limit():
    limit = 0.5
    run = cmglab.run_scenario("attitude", law="lee-V3", rate_limit=limit,
                              plant_options={"slew_rate_limit": 0.05})
    s = run.series
    err = s["attitude_error_deg"]
    assert run.plant == "attitude"
    assert run.summary["steps"] == 2000  # 20 s at 0.01 s
    # The default target: the 47.16 deg roll to (0.4, 0, 0, sqrt 0.84).
    assert err[0] == pytest.approx(2 * math.degrees(math.asin(0.4)), rel=1e-12)
    assert err[-1] < 0.1 * err[0]
    assert np.all(s["max_abs_rate"] <= limit * (1 + 1e-12))
    assert s["rate_limited"].dtype == np.bool_ and s["rate_limited"].any()
    assert run.summary["momentum_drift"] is not None and run.summary["momentum_drift"] < 1e-9


def test_attitude_axis_angle_is_the_same_target():
    # The target as (x, y, z, w) and as a rotation of 2 asin(0.4) about x (axis not normalised):
    # the same quaternion up to rounding, so the same slew to rounding.
    half = math.asin(0.4)
    common = dict(law="lee-V3", duration=2, rate_limit=2.0)
    q = cmglab.run_scenario("attitude", q_target=[0.4, 0, 0, math.cos(half)], **common)
    a = cmglab.run_scenario("attitude", axis=[2, 0, 0], angle_deg=2 * math.degrees(half), **common)
    assert np.allclose(a.series["attitude_error_deg"], q.series["attitude_error_deg"], rtol=0,
                       atol=1e-10)
    assert np.allclose(a.summary["final_gamma"], q.summary["final_gamma"], rtol=0, atol=1e-12)
    other = cmglab.run_scenario("attitude", axis=[0, 1, 0], angle_deg=30, **common)
    assert other.series["attitude_error_deg"][0] == pytest.approx(30, rel=1e-12)


def test_series_shapes_dtypes_and_no_recording():
    run = cmglab.run_scenario("gimbal_kinematics", array="pyramid6", duration=0.2)
    s = run.series
    assert set(s) == {"t", "torque_error", "u_norm", "sigma3", "max_abs_rate", "rate_limited",
                      "gamma"}
    for k in ("t", "torque_error", "u_norm", "sigma3", "max_abs_rate"):
        assert s[k].shape == (200,) and s[k].dtype == np.float64, k
    assert s["gamma"].shape == (200, 6)
    assert run.summary["final_gamma"].shape == (6,)
    # |u^c| of the paper's command, u_1 = sin(t + 1), ...
    t = s["t"]
    u = np.stack([np.sin(t + 1), np.sin(math.sqrt(5) * t - 1), np.sin(math.sqrt(3) * t)], 1)
    assert np.allclose(s["u_norm"], np.linalg.norm(u, axis=1), rtol=1e-14)
    # sigma3: the smallest singular value of F(gamma) at the row's angles.
    for k in (0, 99, 199):
        sv = cmglab.evaluate_index("V3", s["gamma"][k], array="pyramid6").singular_values
        assert s["sigma3"][k] == pytest.approx(min(sv), rel=1e-9, abs=1e-12)
    quiet = cmglab.run_scenario("gimbal_kinematics", array="pyramid6", duration=0.2, record=False)
    assert quiet.series == {}
    assert np.array_equal(quiet.summary["final_gamma"], run.summary["final_gamma"])


@pytest.mark.parametrize("kwargs,field", [
    (dict(plant="gimbal_kinematics", gamma0=[0, 0, 0]), "gamma0: expected 4 angles, got 3"),
    (dict(plant="gimbal_kinematics", gamma0=[0, float("nan"), 0, 0]),
     "gamma0[1]: not a finite number"),
    (dict(plant="wheel"), "plant: unknown plant 'wheel'"),
    (dict(plant="rate_loop", integrator="euler"), "integrator: the rate_loop plant integrates"),
    (dict(plant="rate_loop", integrator="midpoint"), "integrator: unknown integrator 'midpoint'"),
    (dict(plant="gimbal_kinematics", law="foo"), "law: case 'foo': unknown steering law 'foo'"),
    (dict(plant="gimbal_kinematics", dt=0.0), "dt: must be a finite number > 0"),
    (dict(plant="gimbal_kinematics", rate_limit=-1.0), "rate_limit: must be a finite number"),
    (dict(plant="rate_loop", stride=10), "recording.stride: the rate_loop plant records every"),
    (dict(plant="attitude", command=cmglab.SinusoidTorque()), "command: the attitude plant"),
    (dict(plant="attitude", q_target=[0, 0, 0, 2]), "q_target: expected a unit quaternion"),
    (dict(plant="attitude", axis=[1, 0, 0]), "angle_deg: needed with axis"),
    (dict(plant="rate_loop", q_target=[0, 0, 0, 1]), "q_target: applies to the attitude plant"),
    (dict(plant="gimbal_kinematics", omega0=[0, 0, 0]), "omega0: applies to the rate_loop"),
    (dict(plant="rate_loop", inertia_model="rigid"), "inertia_model: unknown inertia model"),
    (dict(plant="attitude", plant_options={"gain": 1}),
     "plant_options: unknown key 'gain' for the attitude plant"),
])
def test_errors_name_the_field(kwargs, field):
    plant = kwargs.pop("plant")
    with pytest.raises(ValueError) as e:
        cmglab.run_scenario(plant, **kwargs)
    assert field in str(e.value)


def test_law_handle_brings_its_array():
    law = cmglab.SteeringLaw("pinv", array="pyramid6")
    run = cmglab.run_scenario("gimbal_kinematics", law=law, duration=0.1)
    assert run.summary["final_gamma"].shape == (6,)
    with pytest.raises(ValueError, match="array: a SteeringLaw brings its own array"):
        cmglab.run_scenario("gimbal_kinematics", law=law, array="pyramid4")
    with pytest.raises(ValueError, match="rate_limit: with a SteeringLaw, give the limit"):
        cmglab.run_scenario("gimbal_kinematics", law=law, rate_limit=1.0)
    # The law's own limit acts, and the series says so.
    limited = cmglab.SteeringLaw("pinv", array="pyramid6", rate_limit=0.3)
    run = cmglab.run_scenario("gimbal_kinematics", law=limited, duration=2)
    assert np.all(run.series["max_abs_rate"] <= 0.3 * (1 + 1e-12))
    assert run.series["rate_limited"].any()


def test_runs_in_threads_equal_sequential_runs():
    # The GIL is released over the run: two threads run at once, with no shared state.
    import threading

    ref = cmglab.run_scenario("attitude", law="lee-V3", duration=2, rate_limit=1.0)
    out = [None, None]

    def work(i):
        out[i] = cmglab.run_scenario("attitude", law="lee-V3", duration=2, rate_limit=1.0)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for o in out:
        assert np.array_equal(o.summary["final_gamma"], ref.summary["final_gamma"])
        assert np.array_equal(o.series["attitude_error_deg"], ref.series["attitude_error_deg"])


def test_mpc_law_from_python_previews_the_scenarios_command():
    # Receding-horizon steering (docs/solvers.md#the-mpc-law) by keywords and by case name: the
    # same law, the same bits; with the scenario's varying u^c the preview (the profile at
    # t + jh) changes the run against the held command.
    if "ipopt" not in cmglab.backend_names():
        pytest.skip("Ipopt not compiled in")
    law = cmglab.SteeringLaw("mpc", backend="ipopt", K=10, h=0.05, preview=1)
    by_keywords = cmglab.run_scenario("gimbal_kinematics", law=law, duration=0.5)
    by_name = cmglab.run_scenario("gimbal_kinematics", law="mpc-k10-preview-ipopt", duration=0.5)
    held = cmglab.run_scenario("gimbal_kinematics", law="mpc-k10-hold-ipopt", duration=0.5)
    assert np.array_equal(by_keywords.summary["final_gamma"], by_name.summary["final_gamma"])
    assert not np.array_equal(by_name.summary["final_gamma"], held.summary["final_gamma"])
    for run in (by_name, held):
        assert np.isfinite(run.summary["max_torque_error"])
        assert run.summary["fallback_steps"] == 0
    with pytest.raises(ValueError, match="mpc.K"):
        cmglab.SteeringLaw("mpc", backend="ipopt", K=0)


def test_rate_bounded_eq8_from_python_meets_the_bound():
    # The rate-bounded eq. (8) (docs/solvers.md#the-eq-8-formulation) by keywords and by case
    # name: the same bits; every step's rates within the limit by construction, where the plain
    # solver law needs the limit's scaling.
    if "nlopt" not in cmglab.backend_names():
        pytest.skip("NLopt not compiled in")
    law = cmglab.SteeringLaw("lee", index="V3", hessian="exact", backend="nlopt", rate_limit=0.3,
                             rate_bounded=True)
    assert law.options["rate_bounded"] is True
    by_keywords = cmglab.run_scenario("gimbal_kinematics", law=law, duration=0.5)
    by_name = cmglab.run_scenario("gimbal_kinematics", law="lee-V3-exact-bounded-rl0.3-nlopt",
                                  duration=0.5)
    assert np.array_equal(by_keywords.summary["final_gamma"], by_name.summary["final_gamma"])
    rates = by_name.series["max_abs_rate"].max()
    assert rates <= 0.3 * (1 + 1e-9)
    assert by_name.summary["solves"] > 0 and by_name.summary["relaxed_solves"] >= 0
    plain = cmglab.run_scenario("gimbal_kinematics", law="lee-V3-exact-rl0.3-nlopt", duration=0.5)
    assert not np.array_equal(plain.summary["final_gamma"], by_name.summary["final_gamma"])
    with pytest.raises(ValueError, match="-bounded"):
        cmglab.SteeringLaw.from_case("lee-V3-bounded")
