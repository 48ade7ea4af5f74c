#!/usr/bin/env python3
"""One steering law on the three plants of the scenario engine (cmglab.run_scenario).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/run_scenarios.py
        [--law lee-V3] [--rate-limit 0.5] [--quick]

gimbal_kinematics: the paper's Sec. 4.2 scenario (u^c, explicit Euler, dt = 1 ms, 40 s);
rate_loop: Sec. 4.3 (omega^e, eq. (25), RK4, dt = 0.1 s, 200 s); attitude: a 47.16 deg roll
under quaternion feedback with the gimbal rates limited to --rate-limit rad/s (RK4,
dt = 0.01 s, 20 s). --quick runs a tenth of each horizon. Prints one line per plant: steps, the
max and rms torque error (units of the rotor momentum per second), fallback steps, momentum
drift, the largest gimbal rate and, for the slew, the attitude error at the start and the end.
"""
import argparse

import numpy as np

import cmglab

HORIZONS = {"gimbal_kinematics": 40.0, "rate_loop": 200.0, "attitude": 20.0}


def run_all(law, rate_limit, quick):
    runs = {}
    for plant, duration in HORIZONS.items():
        extra = {}
        if plant == "attitude":
            extra = dict(rate_limit=rate_limit, plant_options={"slew_rate_limit": 0.05})
        runs[plant] = cmglab.run_scenario(plant, law=law, duration=duration / (10 if quick else 1),
                                          **extra)
    return runs


def report(runs):
    print("%-18s %7s %12s %12s %9s %10s %9s  %s" % ("plant", "steps", "max_err", "rms_err",
                                                     "fallback", "drift", "max_rate", "attitude"))
    for plant, r in runs.items():
        s, m = r.series, r.summary
        drift = "-" if m["momentum_drift"] is None else "%.2e" % m["momentum_drift"]
        att = ""
        if "attitude_error_deg" in s:
            att = "%.2f -> %.3f deg" % (s["attitude_error_deg"][0], s["attitude_error_deg"][-1])
        print("%-18s %7d %12.4e %12.4e %9d %10s %9.4f  %s" % (
            plant, m["steps"], m["max_torque_error"], m["rms_torque_error"], m["fallback_steps"],
            drift, np.max(s["max_abs_rate"]), att))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--law", default="lee-V3", help="case name, e.g. pinv, lee-V3, lee-V2-th0.1")
    p.add_argument("--rate-limit", type=float, default=0.5, help="slew gimbal-rate limit, rad/s")
    p.add_argument("--quick", action="store_true", help="a tenth of each horizon")
    a = p.parse_args()
    report(run_all(a.law, a.rate_limit, a.quick))


if __name__ == "__main__":
    main()
