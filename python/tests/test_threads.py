"""Python threads: eight threads' first calls into a fresh interpreter, with an analytic law and
with each compiled solver back-end, finish (a hang becomes a failure by timeout) and give exactly
what one thread gives. Each case runs in its own interpreter so that the calls really are the
first: the module's lazily initialised state is what deadlocked (docs/python.md#threads)."""
import subprocess
import sys
import textwrap

import pytest

import cmglab

THREADS = 8

SCRIPT = textwrap.dedent("""
    import sys, threading
    import cmglab  # and not numpy: the first array a binding returns imports it (the deadlock)
    case, n = sys.argv[1], int(sys.argv[2])
    barrier = threading.Barrier(n)
    out, errors = [None] * n, []

    def work(i):
        try:
            law = cmglab.SteeringLaw.from_case(case)
            barrier.wait()  # every thread's first simulation starts together
            out[i] = cmglab.simulate_torque(law, duration=0.2)
        except Exception as e:  # reported below: a thread's exception must fail the test
            errors.append(repr(e))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        sys.exit("thread error: " + errors[0])
    import numpy as np
    ref = cmglab.simulate_torque(cmglab.SteeringLaw.from_case(case), duration=0.2)
    for i, r in enumerate(out):
        for k in ("gamma", "rates", "torque_error", "condition_number"):
            if not np.array_equal(r.series[k], ref.series[k]):
                sys.exit(f"thread {i}: {k} differs from the one-thread run")
        if not np.array_equal(r.stats["final_gamma"], ref.stats["final_gamma"]):
            sys.exit(f"thread {i}: final_gamma differs from the one-thread run")
    print("ok", len(out))
""")


def cases():
    solvers = [b for b in cmglab.backend_names() if b != "analytic"]
    return ["lee-V3", "gsr"] + [f"lee-V3-{b}" for b in solvers]


@pytest.mark.parametrize("case", cases())
def test_eight_threads_first_call(case):
    try:
        p = subprocess.run([sys.executable, "-c", SCRIPT, case, str(THREADS)],
                           capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{case}: {THREADS} threads' first simulate_torque hung (killed after 120 s)")
    assert p.returncode == 0, f"{case}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    assert p.stdout.split() == ["ok", str(THREADS)]
