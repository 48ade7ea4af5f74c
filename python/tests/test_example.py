"""The examples in python/examples/ run: compare_laws.py writes its PNG, run_scenarios.py prints
the three plants."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def test_compare_laws_writes_png(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "compare.png"
    p = subprocess.run([sys.executable, SOURCE_DIR / "python" / "examples" / "compare_laws.py",
                        out, "--duration", "2"], capture_output=True, text=True,
                       env=dict(os.environ), timeout=300)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = p.stdout.splitlines()
    assert [l.split()[0] for l in lines[1:4]] == ["pinv", "lee-V3", "lee-V3-th0.1"]


def test_run_scenarios_prints_the_three_plants():
    p = subprocess.run([sys.executable, SOURCE_DIR / "python" / "examples" / "run_scenarios.py",
                        "--quick", "--rate-limit", "0.5"], capture_output=True, text=True,
                       env=dict(os.environ), timeout=300)
    assert p.returncode == 0, p.stderr
    rows = [l.split() for l in p.stdout.splitlines()[1:]]
    assert [r[0] for r in rows] == ["gimbal_kinematics", "rate_loop", "attitude"]
    assert [int(r[1]) for r in rows] == [4000, 200, 200]  # a tenth of 40 s, 200 s, 20 s
    attitude = rows[2]
    assert float(attitude[6]) <= 0.5 * (1 + 1e-12)  # the largest gimbal rate, rad/s
    assert float(attitude[9]) < float(attitude[7])  # the attitude error decreased
