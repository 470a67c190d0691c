"""Ctrl-C stops a long call: the GIL is released and signals are checked between steps."""
import os
import signal
import subprocess
import sys
import time

import pytest

LONG_CALLS = {
    # 200 policy-replicate runs of ~0.1 s each: far longer than the 1.5 s before the signal
    "bandits.run": "maxinfo.bandits.run({'horizon': 3000, 'replicates': 100, "
                   "'policies': ['gp-ucb', 'eps-maxinfo'], 'arms': {'count': 300}}, threads=1)",
    # gamma near 1 and a tiny tolerance: millions of sweeps
    "tabular.soft_value_iteration":
        "maxinfo.tabular.soft_value_iteration(maxinfo.tabular.make_environment('garnet', "
        "size=400, gamma=0.999999)['mdp'], alpha=0.1, tolerance=1e-14, max_iterations=10**9)",
}


@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_sigint_raises_keyboard_interrupt_within_seconds(name):
    code = ("import sys, maxinfo\nprint('started', flush=True)\n" + LONG_CALLS[name] +
            "\nprint('finished')\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.5)
    assert p.poll() is None, "the call ended before the signal: make it longer"
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        pytest.fail(f"{name} ignored Ctrl-C for 20 s")
    assert time.monotonic() - sent < 20
    assert "KeyboardInterrupt" in err, err
    assert "finished" not in out
    assert p.returncode != 0
