"""Python-driven policy loops against the same loop in C++, side by side in one run.

1. GP-UCB on 1000 arms in [0, 1]^2, 1000 steps, stepped from Python (select/observe) and by the
   module's C++ loop (Policy._run_loop); target: Python within 1.5x of C++.
2. The per-call overhead of select + observe: greedy on 10 independent arms, 200 000 steps, the
   Python loop's time per step minus the C++ loop's; target: under 1 us.
Each case alternates the two loops `--repeats` times on fresh policies and reports the minimum
(the machines are shared and noisy). Both loops must play the same arms.
Usage: PYTHONPATH=build/release/python python3 benchmarks/python/bench_python.py [--repeats N]
"""
import argparse
import platform
import time

import numpy as np

from maxinfo import bandits


def python_loop(p, f, z):
    select, observe = p.select, p.observe
    arms = []
    for t in range(1, len(z) + 1):
        a = select(t)
        observe(a, f[a] + z[t - 1])
        arms.append(a)
    return arms


def time_case(make, f, z, repeats):
    best_py, best_cpp = float("inf"), float("inf")
    f_list = f.tolist()
    for _ in range(repeats):
        p = make()
        t0 = time.perf_counter()
        arms_py = python_loop(p, f_list, z.tolist())
        best_py = min(best_py, time.perf_counter() - t0)
        p = make()
        t0 = time.perf_counter()
        arms_cpp = p._run_loop(f, z)
        best_cpp = min(best_cpp, time.perf_counter() - t0)
        if arms_py != list(arms_cpp):
            raise SystemExit("the Python and C++ loops played different arms")
    return best_py, best_cpp


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print(f"machine: {platform.machine()} {platform.processor() or ''}, python "
          f"{platform.python_version()}, repeats {args.repeats} (minimum reported)")

    arms = rng.uniform(size=(1000, 2))
    f = np.sin(3 * arms[:, 0]) * np.cos(2 * arms[:, 1])
    z = 0.1 * rng.standard_normal(1000)
    py_s, cpp_s = time_case(lambda: bandits.make_policy("gp-ucb", arms, horizon=1000, seed=1),
                            f, z, args.repeats)
    print(f"gp-ucb, K = 1000, T = 1000: python {py_s * 1e3:.1f} ms, C++ {cpp_s * 1e3:.1f} ms, "
          f"ratio {py_s / cpp_s:.3f} (target <= 1.5)")

    f = rng.uniform(size=10)
    z = 0.1 * rng.standard_normal(200_000)
    py_s, cpp_s = time_case(lambda: bandits.make_policy("greedy", 10, horizon=200_000, seed=1),
                            f, z, args.repeats)
    per_py, per_cpp = py_s / len(z) * 1e6, cpp_s / len(z) * 1e6
    print(f"greedy, K = 10, T = 200000: python {per_py:.3f} us/step, C++ {per_cpp:.3f} us/step, "
          f"select + observe overhead {per_py - per_cpp:.3f} us (target < 1)")


if __name__ == "__main__":
    main()
