#!/usr/bin/env python3
"""docs/performance.md is rendered by this script from benchmarks/results/*.json; nobody edits it.

  python3 benchmarks/performance_page.py                 render docs/performance.md from the results
  python3 benchmarks/performance_page.py --check         exit 1 if the committed page differs from
                                                         what the results render (ctest docs.performance_page)
  python3 benchmarks/performance_page.py --run [--only SECTION,...] [--build build/release]
                                                         run the benchmarks, store their raw results in
                                                         benchmarks/results/SECTION.json, then render
  python3 benchmarks/performance_page.py --ci-phases LOG --label TEXT
                                                         take the phase table that `bash scripts/test.sh`
                                                         prints at its end from LOG into ci_phases.json
                                                         (the newest two columns are kept), then render

Sections (--only): gp, gp_cli, bandits, bandit_default, tabular, deep, python, sweeps (library and
ci have no --run: the first compares two builds you name, the second is the 40-minute test command).
The render needs nothing but the standard library; --run needs the release build (see --build) and,
for the anchors, Debian's python3-torch and python3-sklearn (`scripts/setup.sh --bench` installs
python3-torch). History stays in git: `git log -p docs/performance.md benchmarks/results`.
"""
import argparse
import difflib
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "benchmarks", "results")
PAGE = os.path.join(ROOT, "docs", "performance.md")
SELF = "python3 benchmarks/performance_page.py"


# ---------------------------------------------------------------------------------------------
# Helpers: formatting, loading Google Benchmark output, the machine.

def fmt(x, digits=3):
    """x with `digits` significant digits (integers below 10 000 in full), k and M above."""
    if x is None:
        return "–"
    if x == 0:
        return "0"
    suffix = ""
    if abs(x) >= 1e6:
        x, suffix = x / 1e6, " M"
    elif abs(x) >= 1e4:
        x, suffix = x / 1e3, " k"
    decimals = max(0, digits - 1 - int(_floor_log10(abs(x))))
    return f"{x:,.{decimals}f}".replace(",", " ") + suffix


def _floor_log10(a):
    import math
    return math.floor(math.log10(a))


def dur(seconds):
    """seconds with the unit that keeps the figure under 1000 where it can."""
    for unit, scale in (("ns", 1e-9), ("µs", 1e-6), ("ms", 1e-3)):
        if abs(seconds) < 1000 * scale:
            return f"{fmt(seconds / scale)} {unit}"
    return f"{fmt(seconds)} s"


def pct(x):
    return f"{100 * x:.0f}%"


def table(header, rows, align=None):
    """A markdown table; align is a string of 'l'/'r' per column (default: first l, rest r)."""
    align = align or "l" + "r" * (len(header) - 1)
    sep = ["---" if a == "l" else "---:" for a in align]
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(sep) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def gb_runs(gb):
    """name -> run of a Google Benchmark JSON: the median aggregate where repetitions were
    asked for, else the single run."""
    runs = gb["benchmarks"]

    def key(name):  # a benchmark's own MinTime shows in its name; the page leaves it out
        return re.sub(r"/min_time:[0-9.]+", "", name)
    medians = {key(r["run_name"]): r for r in runs if r.get("aggregate_name") == "median"}
    if medians:
        return medians
    return {key(r["name"]): r for r in runs if r.get("run_type") == "iteration"}


def secs(run, which="cpu_time"):
    return run[which] * UNIT[run["time_unit"]]


def relpath(p):
    """p relative to the repository when it lies inside it; never a path of this machine."""
    a = os.path.abspath(p)
    if a == ROOT or a.startswith(ROOT + os.sep):
        return os.path.relpath(a, ROOT)
    return os.path.basename(a.rstrip(os.sep))


def cmake_cache(build):
    cache = {}
    path = os.path.join(build, "CMakeCache.txt")
    if os.path.exists(path):
        for line in open(path, encoding="utf-8", errors="replace"):
            m = re.match(r"([A-Za-z_0-9]+):[A-Z]+=(.*)", line.rstrip("\n"))
            if m:
                cache[m[1]] = m[2]
    return cache


def build_info(build):
    """The compiler and flags of a build folder, as words (no paths)."""
    c = cmake_cache(build)
    btype = c.get("CMAKE_BUILD_TYPE", "")
    flags = " ".join(x for x in (c.get("CMAKE_CXX_FLAGS_" + btype.upper(), ""),
                                 c.get("CMAKE_CXX_FLAGS", "")) if x).strip()
    compiler = c.get("CMAKE_CXX_COMPILER", "c++")
    version = ""
    try:
        first = subprocess.run([compiler, "--version"], capture_output=True, text=True,
                               check=False).stdout.splitlines()[0]
        m = re.search(r"(\d+\.\d+\.\d+)", first)
        name = "clang++" if "clang" in first else "g++"
        version = f"{name} {m[1]}" if m else first
    except (OSError, IndexError):
        version = os.path.basename(compiler)
    preset = os.path.basename(os.path.abspath(build))
    return {"preset": preset, "build_type": btype, "flags": flags, "compiler": version}


def dpkg_version(pkg):
    r = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True,
                       text=True, check=False)
    v = r.stdout.strip()
    return re.sub(r"^\d+:", "", v).split("-")[0].split("+")[0] if v else ""


def machine_info():
    """The CPU model, cores, memory and whether it is a VM, from /proc (no paths, no load)."""
    cpu = {}
    for line in open("/proc/cpuinfo", encoding="utf-8"):
        k, _, v = line.partition(":")
        k, v = k.strip(), v.strip()
        if k in ("model name", "cpu family", "model", "flags") and k not in cpu:
            cpu[k] = v
        if not line.strip() and cpu:
            break
    flags = cpu.get("flags", "").split()
    mem_kb = 0
    for line in open("/proc/meminfo", encoding="utf-8"):
        if line.startswith("MemTotal:"):
            mem_kb = int(line.split()[1])
    isa = "AVX-512" if "avx512f" in flags else ("AVX2" if "avx2" in flags else "SSE")
    return {"cpu": cpu.get("model name", "unknown CPU"), "family": cpu.get("cpu family", ""),
            "model": cpu.get("model", ""), "isa": isa, "cores": len(os.sched_getaffinity(0)),
            "memory_gib": round(mem_kb / 1048576, 1), "vm": "hypervisor" in flags}


def machine_line(page):
    m, b = page["machine"], page.get("build")
    s = (f"{m['cpu']} (family {m['family']}, model {m['model']}; {m['isa']} capable), "
         f"{m['cores']} cores{' of a VM' if m['vm'] else ''}, {m['memory_gib']} GiB")
    if b:
        s += (f"; {b['compiler']}, the `{b['preset']}` build "
              f"({b['build_type']}: `{b['flags']}`)")
    for k, v in page.get("versions", {}).items():
        s += f", {k} {v}"
    return s + "."


def run_cmd(argv, env=None, log=None, cwd=ROOT):
    """Runs argv from the repository root; returns its stdout (stderr goes to the terminal)."""
    print("+ " + " ".join(shlex.quote(a) for a in argv), file=sys.stderr, flush=True)
    e = dict(os.environ)
    e.update(env or {})
    r = subprocess.run(argv, cwd=cwd, env=e, stdout=subprocess.PIPE, text=True, check=False)
    if log is not None:
        log.write(r.stdout)
    if r.returncode != 0:
        sys.exit(f"performance_page: {' '.join(argv)} exited {r.returncode}\n{r.stdout[-2000:]}")
    return r.stdout


def nice():
    return ["nice", "-n", "5"]


def display(argv, env=None):
    """The command as the page prints it: repository-relative paths, temporary ones as $T/NAME."""
    tmp = tempfile.gettempdir() + os.sep

    def one(a):
        a = str(a)
        if "=" in a and not a.startswith("-") and os.path.isabs(a.split("=", 1)[1]):
            k, v = a.split("=", 1)
            return f"{k}={one(v)}"
        if a.startswith("--") and "=" in a:
            k, v = a.split("=", 1)
            return f"{k}={one(v)}" if os.path.isabs(v) else shlex.quote(a)
        if a.startswith(tmp):
            return "$T/" + os.path.basename(a.rstrip(os.sep))
        if os.path.isabs(a) and not a.startswith("/usr/"):
            return relpath(a)
        return shlex.quote(a)
    def val(v):  # a shell substitution stays as written
        v = str(v)
        return v if v.startswith("$(") else one(v)
    return " ".join([f"{k}={val(v)}" for k, v in (env or {}).items()] + [one(a) for a in argv])


def scrub(text):
    """text without the temporary folders of the run that printed it."""
    return re.sub(re.escape(tempfile.gettempdir()) + r"/[^/\s]+", "$T", text)


def write_result(name, obj):
    os.makedirs(RESULTS, exist_ok=True)
    path = os.path.join(RESULTS, name + ".json")
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1, sort_keys=False)
        f.write("\n")
    os.replace(path + ".tmp", path)


def load(name):
    path = os.path.join(RESULTS, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def gbench(name, build, binary, args, env=None, extra=None):
    """Runs one Google Benchmark program with JSON output into benchmarks/results/NAME.json,
    then adds the page's record (the command, the machine, the build) and drops the context's
    machine path and host name."""
    out = os.path.join(RESULTS, name + ".json")
    os.makedirs(RESULTS, exist_ok=True)
    exe = os.path.join(build, "benchmarks", binary)
    argv = [exe] + args + ["--benchmark_format=json", f"--benchmark_out={relpath(out)}",
                           "--benchmark_out_format=json"]
    run_cmd(nice() + argv, env=env)
    gb = json.load(open(out, encoding="utf-8"))
    gb["context"]["executable"] = relpath(exe)
    gb["context"].pop("host_name", None)
    gb["page"] = {"command": display(argv, env), "machine": machine_info(),
                  "build": build_info(build),
                  "versions": {"Google Benchmark": dpkg_version("libbenchmark-dev"),
                               "Eigen": dpkg_version("libeigen3-dev")}}
    gb["page"].update(extra or {})
    write_result(name, gb)
    return gb


def timed(argv, env=None):
    """Wall, user and sys seconds and peak RSS (KB) of argv, by GNU time, and its stdout."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        out = run_cmd(nice() + ["/usr/bin/time", "-o", t.name, "-f", "%e %U %S %M"] + argv,
                      env=env)
        wall, user, sys_, rss = t.read().split()[-4:]
    return {"wall_s": float(wall), "user_s": float(user), "sys_s": float(sys_),
            "peak_rss_kb": int(rss), "stdout": out}


# ---------------------------------------------------------------------------------------------
# GP core: bench_gp, with the scikit-learn loop as its anchor.

SKLEARN_LOOP = r'''
import math, sys, time
import numpy as np
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern
K, T, d, noise, delta = 1000, 1000, 2, 0.01, 0.1
rng = np.random.default_rng(20260601)
arms = rng.uniform(size=(K, d))
kern = ConstantKernel(1.0, "fixed") * Matern(0.2, "fixed", nu=2.5)
f = np.linalg.cholesky(kern(arms) + 1e-8 * np.eye(K)) @ rng.standard_normal(K)
X, y, regret, chosen = [], [], 0.0, set()
t0 = time.process_time()
for t in range(1, T + 1):
    beta = 2 * math.log(K * t * t * math.pi ** 2 / (6 * delta))
    if X:
        gp = GaussianProcessRegressor(kern, alpha=noise, optimizer=None, normalize_y=False)
        gp.fit(np.array(X), np.array(y))
        mu, sd = gp.predict(arms, return_std=True)
    else:
        mu, sd = np.zeros(K), np.ones(K)
    a = int(np.argmax(mu + math.sqrt(beta) * sd))
    X.append(arms[a]); y.append(f[a] + math.sqrt(noise) * rng.standard_normal())
    regret += f.max() - f[a]; chosen.add(a)
print(f"sklearn_loop seconds={time.process_time() - t0:.4f} cumulative_regret={regret:.4f} "
      f"distinct_arms={len(chosen)} sklearn={__import__('sklearn').__version__}")
'''


def run_gp(build, a):
    extra = {}
    py = "/usr/bin/python3"
    env = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    gb = gbench("gp", build, "bench_gp", [f"--benchmark_min_time={a.min_time}"])
    ok = subprocess.run([py, "-c", "import sklearn"], capture_output=True).returncode == 0
    if ok:
        argv = [py, "benchmarks/performance_page.py", "--sklearn-loop"]
        out = run_cmd(nice() + argv, env=env)
        m = re.search(r"seconds=([\d.]+) cumulative_regret=([\d.]+) distinct_arms=(\d+) "
                      r"sklearn=(\S+)", out)
        extra["sklearn"] = {"command": display(argv, env), "cpu_s": float(m[1]),
                            "cumulative_regret": float(m[2]), "distinct_arms": int(m[3]),
                            "version": m[4]}
    else:
        extra["sklearn"] = {"missing": "scikit-learn is not installed (apt-get install "
                                       "python3-sklearn)"}
    gb["page"].update(extra)
    write_result("gp", gb)


def render_gp(r):
    g = gb_runs(r)
    p = r["page"]
    dram = g["BM_MemoryBandwidth/read/MiB:256"]["GB_per_s"]
    l3 = g["BM_MemoryBandwidth/read/MiB:8"]["GB_per_s"]
    triad = g["BM_MemoryBandwidth/triad/MiB:256"]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only gp   # runs:",
           p["command"]]
    sk = p.get("sklearn", {})
    if "command" in sk:
        out.append(sk["command"] + "   # the scikit-learn anchor, same run")
    out += ["```", ""]
    out.append(
        "Problem everywhere: Matérn-5/2 kernel, lengthscale 0.2, outputscale 1, noise variance "
        "0.01, d = 2, inputs and K = 1000 arms uniform in [0, 1)², fixed seeds; n is the number "
        "of observations already held. Times are CPU time (one core). Ratios are taken within "
        "this one run.")
    out += ["", "### Memory bandwidth (the bound for the tables below)", "",
            "`BM_MemoryBandwidth`, one core: a sum over an array (read), and the STREAM triad "
            "a = b + s·c over three 256 MiB arrays (3 arrays counted; with write-allocate, 4).", ""]
    out.append(table(["probe", "GB/s"], [
        ["read of a 256 MiB array (DRAM)", fmt(dram)],
        ["read of an 8 MiB array (about V at n = 1000; L3 on this machine)", fmt(l3)],
        ["triad over 3 × 256 MiB", f"{fmt(triad['GB_per_s'])} "
                                   f"({fmt(triad['GB_per_s_write_alloc'])} with write-allocate)"]]))
    out += ["", "### Incremental update against a full refit (per observation)", "",
            "- `BM_IncrementalAdd/n`: one `gp.add(x, y)` + `cache.sync(gp)` on a GP and cache "
            "that hold n observations (restored every 10 adds, storage reserved).",
            "- `BM_GpAddOnly/n`: the `gp.add` half alone.",
            "- `BM_FullRefit/n`: `gp.fit(X_{n+1}, y)` plus a new `PosteriorCache` on the arms: "
            "what a library without incremental updates does per observation.",
            "- Cache bytes: `PosteriorCache::bytes_per_update()` (reads V, 8·n·K bytes, writes "
            "the new column, μ and σ²); L bytes: the Cholesky factor's lower triangle that the "
            "forward solve of `add` reads, 8·n(n+1)/2. The last column divides the streamed rate "
            "by the DRAM read rate of the same run.", ""]
    rows = []
    for n in (100, 1000, 4000):
        inc, add, ref = (g[f"BM_IncrementalAdd/{n}"], g[f"BM_GpAddOnly/{n}"],
                         g[f"BM_FullRefit/{n}"])
        rows.append([n, dur(secs(inc)), dur(secs(add)),
                     dur(secs(ref)), f"{secs(ref) / secs(inc):.0f}×",
                     f"{inc['cache_bytes'] / 1e6:.2f} MB", f"{add['L_bytes'] / 1e6:.3f} MB",
                     fmt(inc["total_GB_per_s"]), pct(inc["total_GB_per_s"] / dram)])
    out.append(table(["n", "add + sync", "GP add only", "full refit", "refit / add",
                      "cache bytes / update", "L bytes / add", "GB/s streamed (cache + L)",
                      "of the DRAM read rate"], rows))
    out += ["", "### Predicting μ and σ² for the K = 1000 arms", ""]
    rows = []
    for n in (100, 1000, 4000):
        pr, cr = g[f"BM_PredictArms/{n}"], g[f"BM_CacheRead/{n}"]
        rows.append([n, dur(secs(pr)), dur(secs(cr)),
                     fmt(secs(pr) / secs(cr), 2)])
    out.append(table(["n", "`gp.predict(arms)`, from scratch (O(n²K))",
                      "`BM_CacheRead`: argmax μ + √β σ from the cache (O(K))", "ratio"], rows))
    cache, refit = g["BM_GpUcbLoop/cache/iterations:1"], g["BM_GpUcbLoop/refit/iterations:1"]
    tc = secs(cache)
    step_bytes = cache["cache_bytes_per_step"] + cache["L_bytes_per_step"]
    total_bytes = step_bytes * 1000
    out += ["", "### GP-UCB, 1000 steps on 1000 arms", "",
            "f is drawn once from the GP prior at the arms; each observation is f(x_t) + "
            "N(0, 0.01); x_t = argmax μ + √β_t σ with β_t = 2 log(K t² π² / (6δ)), δ = 0.1. "
            "`cache`: `gp.add` + `cache.sync` each step (storage reserved); `refit`: a fresh "
            "`GaussianProcess` fitted to all the data each step, then `predict(arms)`. The program "
            "aborts unless both loops pick the same arms over the first 100 steps. The "
            "scikit-learn row is the same loop with `GaussianProcessRegressor` (fixed kernel, "
            "`optimizer=None`), refitted every step, one BLAS thread, on its own draw of f "
            "(numpy's generator), so its regret is of another instance. The bound rows divide the "
            "bytes the cache loop streams (cache + L, "
            f"{step_bytes / 1e6:.2f} MB per step on average) by the read rates measured above.", ""]
    rows = [["`BM_GpUcbLoop/cache`", f"**{dur(tc)}**", "1",
             fmt(cache["cumulative_regret"], 6), int(cache["distinct_arms"])],
            ["`BM_GpUcbLoop/refit` (ours, refitting)", dur(secs(refit)),
             f"**{secs(refit) / tc:.0f}×**", fmt(refit["cumulative_regret"], 6),
             int(refit["distinct_arms"])]]
    if "cpu_s" in sk:
        rows.append([f"scikit-learn {sk['version']}, refitting", dur(sk['cpu_s']),
                     f"**{sk['cpu_s'] / tc:.0f}×**", fmt(sk["cumulative_regret"], 6),
                     sk["distinct_arms"]])
    else:
        rows.append(["scikit-learn, refitting", "not measured: " + sk.get("missing", ""), "", "",
                     ""])
    rows.append(["bound: bytes / DRAM read rate", dur(total_bytes / dram / 1e9),
                 f"{total_bytes / dram / 1e9 / tc:.2f}×", "", ""])
    rows.append(["bound: bytes / 8 MiB read rate", dur(total_bytes / l3 / 1e9),
                 f"{total_bytes / l3 / 1e9 / tc:.2f}×", "", ""])
    out.append(table(["loop", "time", "÷ cache loop", "cumulative regret", "distinct arms"],
                     rows))
    same = refit.get("steps_same_as_cache")
    out += ["", f"- Both of our loops agreed on {int(same)} of the 1000 steps "
                f"(`steps_same_as_cache`)." if same is not None else "",
            f"- Target, under 0.5 s on one core: **{'met' if tc < 0.5 else 'missed'}** "
            f"({dur(tc)}).",
            f"- Target, at least 25× faster than our refitting loop: "
            f"**{'met' if secs(refit) / tc >= 25 else 'missed'}** ({secs(refit) / tc:.0f}×).",
            f"- The cache loop streams at {pct(total_bytes / l3 / 1e9 / tc)} of the 8 MiB read "
            "rate: at the end V and L are 8 MB each, so it streams mostly from L3, and is "
            "bandwidth-bound.",
            "- The refit loop allocates n×n and n×K temporaries that grow each step, just above "
            "glibc's adaptive mmap threshold; in a fresh process each is a new mapping and page "
            "faults can double its time. In this program the micro benchmarks run first and raise "
            "the threshold, so the ratio above is compute and memory cost (the conservative one)."]
    out += ["", "### Memory", "",
            "`BM_Memory/n` fits a GP to n points and builds the cache on the K arms, and measures "
            "the heap each holds (glibc `mallinfo2`) against the headers' model: 8n² bytes for L, "
            "8nK for V.", ""]
    rows = []
    for n in (1000, 4000):
        m = g[f"BM_Memory/{n}/iterations:1"]
        rows.append([n, f"{m['gp_heap_bytes'] / 1e6:.2f} MB", f"{m['L_8n2_bytes'] / 1e6:.2f} MB",
                     f"{m['cache_heap_bytes'] / 1e6:.2f} MB", f"{m['V_8nK_bytes'] / 1e6:.2f} MB",
                     f"{m['heap_over_model']:.3f}"])
    out.append(table(["n", "GP heap", "8n² (L)", "cache heap", "8nK (V)", "measured / model"],
                     rows))
    out += ["", "Not in these figures: growth by `add()` without `reserve()` (capacity doubles "
                "from 16, and the factor is stored as a full square, so L can reach 4 × 8n² and V "
                "2 × 8nK), and transient peaks (`fit()` holds K + σ²I, the LLT's copy and L at "
                "once; a rebuild of the cache holds V and its transpose)."]
    return "\n".join(o for o in out if o is not None)


# ---------------------------------------------------------------------------------------------
# maxinfo gp: hyperparameter fitting from the CLI, 1 and 2 threads.

GP_CLI_N = 1000


def run_gp_cli(build, a):
    exe = os.path.join(build, "bin", "maxinfo")
    rows, sums = [], []
    with tempfile.TemporaryDirectory() as t:
        cmds = []
        for threads in (1, 2):
            out = os.path.join(t, f"g{threads}")
            argv = [exe, "gp", "--set", f"synthetic.n={GP_CLI_N}", "--out", out, "--force",
                    "--quiet", "--threads", str(threads)]
            t_ = timed(argv)
            t_.pop("stdout")
            rows.append(dict(threads=threads, **t_))
            cmds.append("/usr/bin/time " + display(argv).replace(t, "$T"))
            sums.append(open(os.path.join(out, "summary.json"), "rb").read())
    write_result("gp_cli", {"page": {"commands": cmds, "machine": machine_info(),
                                     "build": build_info(build)},
                            "n": GP_CLI_N, "runs": rows, "summaries_identical": sums[0] == sums[1]})


def render_gp_cli(r):
    p = r["page"]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only gp_cli   # runs:"]
    out += p["commands"] + ["```", ""]
    out.append(
        f"The built-in data with n = {r['n']} (1-D, Matérn-5/2, 6 starts of L-BFGS on the log "
        "marginal likelihood). Each evaluation costs O(n³): the Cholesky factor (n³/3) and K_y⁻¹ "
        "for the trace term (about 2n³). The starts run in parallel (`--threads`), with the n × n "
        "buffers allocated once per start and K_y factorised in place.")
    out.append("")
    base = r["runs"][0]["wall_s"]
    out.append(table(["threads", "wall", "user", "system", "÷ 1 thread (same run)"], [
        [x["threads"], f"{x['wall_s']:.1f} s", f"{x['user_s']:.1f} s", f"{x['sys_s']:.2f} s",
         f"{x['wall_s'] / base:.2f}"] for x in r["runs"]]))
    out += ["", "summary.json of the two runs is " +
            ("byte-identical." if r["summaries_identical"] else "**not** identical.")]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Bandits: bench_bandits.

KERNEL_POLICIES = ["greedy", "eps-greedy", "eps-maxinfo", "boltzmann", "boltzmann-maxinfo",
                   "gp-ucb", "gp-ts", "max-variance"]
KERNEL_N = [0, 250, 500, 1000, 1500, 2000]


def run_bandits(build, a):
    gbench("bandits", build, "bench_bandits",
           [f"--benchmark_min_time={a.min_time}", "--benchmark_repetitions=3",
            "--benchmark_report_aggregates_only=true"])


def crossover(ns, arm, data):
    """The n (linear interpolation) where the data form's per-step cost reaches arm space's."""
    for i in range(1, len(ns)):
        d0, d1 = data[i - 1] - arm[i - 1], data[i] - arm[i]
        if d0 < 0 <= d1:
            return ns[i - 1] + (ns[i] - ns[i - 1]) * (-d0) / (d1 - d0)
    return None


def render_bandits(r):
    g = gb_runs(r)
    p = r["page"]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only bandits   # runs:",
           p["command"], "```", "",
           "Medians of 3 repetitions, CPU time; the ratios are within this run.", "",
           "### Kernel policies: per-step cost at K = 1000 as n grows", "",
           "Problem: gp-sample, RBF ℓ = 0.2, outputscale 1, d = 2, σ_n = 0.1, K = 1000 random "
           "arms; the model is the generating kernel, so nothing is refitted. Built through the "
           "public API (`parse_bandit_settings`, `draw_instance`, `make_belief` with "
           "`model.representation` = `arms` (`ArmSpaceGpBelief`) or `data` (`GpBelief`), "
           "`make_policy`). The belief is first filled with n observations of random arms; after "
           "one untimed `select` (where gp-ts builds its prior factor) 20 steps are timed "
           "(`select` + `instance.observe` + `observe`): each figure is the mean over n … n + 19.",
           "", "µs per step:", ""]
    rows, cost = [], {}
    for rep in ("arms", "data"):
        for pol in KERNEL_POLICIES:
            v = [secs(g[f"BM_KernelStep/{rep}/{pol}/n:{n}/iterations:20"]) * 1e6 for n in KERNEL_N]
            cost[rep, pol] = v
            rows.append([pol, rep] + [fmt(x) for x in v])
    out.append(table(["policy", "repr."] + [f"n = {n}" for n in KERNEL_N], rows, "ll" + "r" * 6))
    first = {rep: secs(g[f"BM_GpTsFirstSample/{rep}/iterations:3"]) * 1e3 for rep in ("arms", "data")
             if f"BM_GpTsFirstSample/{rep}/iterations:3" in g}
    non_ts = [pol for pol in KERNEL_POLICIES if pol != "gp-ts"]
    arm_avg = [statistics.median(cost["arms", pol][i] for pol in non_ts) for i in range(6)]
    data_avg = [statistics.median(cost["data", pol][i] for pol in non_ts) for i in range(6)]
    x_non = crossover(KERNEL_N, arm_avg, data_avg)
    x_ts = crossover(KERNEL_N, cost["arms", "gp-ts"], cost["data", "gp-ts"])
    out += ["", "- gp-ts's first draw on a fresh belief (`BM_GpTsFirstSample`) builds the K × K "
                "prior matrix and its Cholesky factor, once per run or hyperparameter refit: " +
            ", ".join(f"{fmt(v)} ms ({k})" for k, v in first.items()) + ".",
            "- Arm space costs the same at every n: the rank-one update of the 1000 × 1000 "
            "covariance dominates (its lower triangle, 4 MB, is read and written each step). "
            "gp-ts adds a triangular and a symmetric K × K matrix–vector product per draw.",
            "- The data form grows with n (O(nK + n²)); the policy rule itself is negligible next "
            "to the belief update.",
            "- Crossover, per step (linear interpolation of the medians): the data form is cheaper "
            f"up to n ≈ {fmt(x_non, 2) if x_non else '–'} for the non-TS policies (median over "
            f"them) and n ≈ {fmt(x_ts, 2) if x_ts else '–'} for gp-ts. "
            "`model.representation: auto` picks arm space when K² ≤ KT/2 + T²/6."]
    out += ["", "### Independent-arm policies: per policy-step", "",
            "Problems bernoulli-arms and gaussian-arms (σ_n = 0.1), means uniform in [0, 1], K = 9 "
            "and K = 100. Each timed iteration is a whole run of T = 10 000 steps from a fresh "
            "belief (built with the timer paused). A policy-step (`BM_IndependentStep`) is "
            "`select` + `instance.observe` + `observe`; a runner step (`BM_RunPolicy`, "
            "`run_policy` ÷ T) adds the trace, `recommend()` and the belief's construction, and is "
            "what summary.csv reports as time per step. The runner uses another policy stream, so "
            "trajectory-dependent rules can come out cheaper there.", "", "ns per step:", ""]
    order = ["ucb1", "kl-ucb", "ts", "boltzmann-gumbel", "eps-greedy", "eps-maxinfo",
             "boltzmann", "boltzmann-maxinfo", "greedy"]
    pols = sorted({k.split("/")[3] for k in g if k.startswith("BM_IndependentStep/")},
                  key=lambda s: (order.index(s) if s in order else len(order), s))
    rows, miss9, miss100 = [], [], []
    for pol in pols:
        row = [pol]
        for prob in ("bernoulli-arms", "gaussian-arms"):
            for k in (9, 100):
                v = g[f"BM_IndependentStep/{prob}/K:{k}/{pol}"]["per_step"] * 1e9
                (miss9 if k == 9 else miss100).append((v >= 200, pol, prob))
                row.append(f"**{fmt(v)}**" if v >= 200 and k == 9 else fmt(v))
        for prob in ("bernoulli-arms", "gaussian-arms"):
            row.append(" / ".join(fmt(g[f"BM_RunPolicy/{prob}/K:{k}/{pol}"]["per_step"] * 1e9)
                                  for k in (9, 100)))
        rows.append(row)
    out.append(table(["policy", "bernoulli K = 9", "bernoulli K = 100", "gaussian K = 9",
                      "gaussian K = 100", "runner: bern. 9 / 100", "runner: gauss. 9 / 100"], rows))
    m9 = [f"{pol} on {prob}" for bad, pol, prob in miss9 if bad]
    ok100 = sorted({pol for bad, pol, prob in miss100 if not bad}
                   - {pol for bad, pol, prob in miss100 if bad})
    out += ["", f"- Target, under 0.2 µs per policy-step at K = 9: met by "
                f"{len(miss9) - len(m9)} of the {len(miss9)} policy × problem pairs"
            + (f"; missed (bold) by {', '.join(m9)}." if m9 else "."),
            "- At K = 100 every rule scans all K arms each step, so the cost is about linear in "
            "K; under 0.2 µs there: " + (", ".join(ok100) if ok100 else "none") + ".",
            "- kl-ucb keeps one bracketing point of kl per arm (`bandits::KlUcbArgmax`), so only "
            "arms whose cap reaches the best lower bound get an exact solve; ts caches each arm's "
            "Marsaglia–Tsang constants and draws one 64-bit word per gamma candidate.",
            "- The issue's anchor, SMPyBandits' own reported time per policy-step, is not measured "
            "here: SMPyBandits is not packaged for Debian, so no ratio is given."]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# The default `maxinfo bandit` run: default_run.sh.

def run_bandit_default(build, a):
    exe = os.path.join(build, "bin", "maxinfo")
    with tempfile.TemporaryDirectory() as t:
        argv = ["bash", "benchmarks/bandits/default_run.sh", exe]
        out = run_cmd(nice() + argv, env={"BENCH_OUT": t})
    runs = []
    for m in re.finditer(r"threads=(\d+): ([\d.]+) s (\d+) KB \(user ([\d.]+) s, sys ([\d.]+) s\)"
                         r".*\n.*meta.json\): *([\d.]+) s", out):
        runs.append({"threads": int(m[1]), "wall_s": float(m[2]), "peak_rss_kb": int(m[3]),
                     "user_s": float(m[4]), "sys_s": float(m[5]), "run_seconds": float(m[6])})
    summary = scrub(out.split("summary (2 threads):\n", 1)[-1].split("run folders:")[0].rstrip())
    write_result("bandit_default", {
        "page": {"command": display(["benchmarks/bandits/default_run.sh", exe],
                                    {"BENCH_OUT": "$(mktemp -d)"}),
                 "machine": machine_info(), "build": build_info(build)},
        "runs": runs, "identical": "identical on 1 and 2 threads" in out, "summary": summary})


def render_bandit_default(r):
    p = r["page"]
    one = r["runs"][0]
    out = [f"Machine: {machine_line(p)}", "", "```sh",
           SELF + " --run --only bandit_default   # runs:", p["command"], "```", "",
           "The README's main job: gp-sample, RBF, d = 2, K = 500, σ_n = 0.1, T = 2000, 20 "
           "replicates, the 7 default policies (280 000 policy-steps); `auto` picks arm space. "
           "The script runs it on 1 and then 2 threads under `/usr/bin/time`.", ""]
    out.append(table(["threads", "wall", "peak RSS", "user + sys CPU", "simulation (`run_seconds`)",
                      "wall ÷ 1 thread (same run)"],
                     [[x["threads"], f"{x['wall_s']:.2f} s", f"{x['peak_rss_kb'] / 1024:.1f} MB",
                       f"{x['user_s'] + x['sys_s']:.2f} s", f"{x['run_seconds']:.2f} s",
                       f"{x['wall_s'] / one['wall_s']:.2f}"] for x in r["runs"]]))
    two = r["runs"][-1]
    out += ["", f"- Target, under 60 s on 2 cores: **{'met' if two['wall_s'] < 60 else 'missed'}** "
                f"({two['wall_s']:.1f} s).",
            "- steps.csv is " + ("byte-identical" if r["identical"] else "**not** identical") +
            " on 1 and 2 threads.",
            "- The wall time beyond the simulation is writing steps.csv and the other CSVs and "
            "drawing the plots. Each running (policy, replicate) holds its own 500 × 500 "
            "covariance (2 MB); `maxinfo` does not link libtorch (the deep commands are in "
            "`maxinfo-deep`).", "", "The summary it printed (2 threads):", "", "```", scrub(r["summary"]),
            "```"]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Tabular: bench_tabular.

def run_tabular(build, a):
    gbench("tabular", build, "bench_tabular",
           [f"--benchmark_min_time={max(a.min_time, 0.2)}", "--benchmark_repetitions=3",
            "--benchmark_report_aggregates_only=true"])


def render_tabular(r):
    g = gb_runs(r)
    p = r["page"]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only tabular   # runs:",
           p["command"], "```", "",
           "One soft value iteration sweep, V = α·logsumexp((Q+βI)/α) for every state, then "
           "Q = r + γPV over the sparse rows (α = 0.1, β = 0.5, γ = 0.99), against its anchor, a "
           "plain streaming pass that reads the same bytes once and sums them (successor indices "
           "4 B, probabilities 8 B, row_start 8 B, r, Q and I 8 B each per (s, a)). Medians of 3 "
           "repetitions, CPU time; the ratio is within this run.", ""]
    rows = []
    for i in (0, 1):
        sw, st = g[f"BM_SoftValueIterationSweep/{i}"], g[f"BM_StreamingPass/{i}"]
        ratio = secs(st) / secs(sw)
        rows.append([sw.get("label", str(i)), f"{fmt(secs(sw) * 1e6)} µs",
                     fmt(sw["items_per_second"]), fmt(sw["bytes_per_second"] / 1e9),
                     f"{fmt(secs(st) * 1e6)} µs", fmt(st["bytes_per_second"] / 1e9),
                     f"**{pct(ratio)}**", "met" if ratio >= 0.5 else "missed"])
    out.append(table(["problem", "sweep", "sweeps/s", "sweep GB/s", "streaming pass",
                      "streaming GB/s", "sweep rate ÷ streaming rate", "target ≥ 50%"], rows))
    out += ["", "- The soft state value is vectorised: all S·A shifted exponents go through "
                "Eigen's `exp` in one flat array (one scalar `std::exp` per (s, a) made the sweep "
                "compute-bound), and with two actions V = max + α log(1 + exp(−|x₀ − x₁|/α)), one "
                "`exp` and one `log` per state. A sweep allocates nothing (`SoftValueScratch`).",
            "- With one successor per row (DeepSea) the backup is one loop over restrict "
            "pointers, which the compiler vectorises with gathers. DeepSea's 0.1 MB sit in L1/L2, "
            "so its anchor runs far above DRAM speed and the margin there is thin."]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Deep: benchmarks/deep/run.sh (bench_deep four times, then sac_update.py).

DEEP_TAGS = ["ob1", "ob2", "ob1-malloc", "torchmm"]
AGENTS = ["sac", "maxinfosac", "eps_maxinfosac", "sac_intrinsic", "redq", "maxinforedq", "droq",
          "maxinfodroq", "oac", "maxinfooac"]


def run_deep(build, a):
    if os.path.abspath(build) != os.path.join(ROOT, "build", "release"):
        sys.exit("performance_page: benchmarks/deep/run.sh builds and runs build/release only")
    with tempfile.TemporaryDirectory() as t:
        env = {"BENCH_OUT": t, "BENCH_MIN_TIME": str(a.deep_min_time),
               "PY_SECONDS": str(a.py_seconds)}
        out = run_cmd(nice() + ["bash", "benchmarks/deep/run.sh"], env=env)
        bench = {}
        for tag in DEEP_TAGS:
            gb = json.load(open(os.path.join(t, f"bench_{tag}.json"), encoding="utf-8"))
            gb["context"].pop("host_name", None)
            gb["context"]["executable"] = relpath(gb["context"]["executable"])
            bench[tag] = gb
        python = {}
        for ob in (1, 2):
            path = os.path.join(t, f"python_ob{ob}.txt")
            if os.path.exists(path):
                python[str(ob)] = open(path, encoding="utf-8").read().splitlines()
    summary = out.split("==================== summary ====================\n", 1)[-1]
    summary = "\n".join(l for l in summary.splitlines() if t not in l)
    write_result("deep", {
        "page": {"command": display(["benchmarks/deep/run.sh"],
                                    {"BENCH_MIN_TIME": a.deep_min_time,
                                     "PY_SECONDS": a.py_seconds}),
                 "machine": machine_info(), "build": build_info(build),
                 "versions": {"libtorch": dpkg_version("libtorch-dev"),
                              "python3-torch": dpkg_version("python3-torch")}},
        "bench": bench, "python": python, "summary": summary.splitlines()})


def python_best(r):
    best = None
    for ob, lines in r.get("python", {}).items():
        for line in lines:
            m = re.search(r"threads=(\d+) updates_per_s=([\d.]+)", line)
            if m and (best is None or float(m[2]) > best[0]):
                best = (float(m[2]), int(m[1]), int(ob))
    return best


def render_deep(r):
    p = r["page"]
    runs = {tag: gb_runs(gb) for tag, gb in r["bench"].items()}
    tuned, ob1, ob2, tmm = runs["ob1-malloc"], runs["ob1"], runs["ob2"], runs["torchmm"]
    dnnl = tuned["BM_MatmulDnnl/real_time"]["GFLOP/s"]
    mm = tuned["BM_Matmul/threads:1/real_time"]["GFLOP/s"]
    out = [f"Machine: {machine_line(p)} CPU only (no GPU numbers).", "", "```sh",
           SELF + " --run --only deep   # runs:", p["command"], "```", ""]
    out += [
        "`bench_deep` times a 256×256×256 float32 product (torch::mm on OpenBLAS, and "
        "`dnnl_sgemm`, the oneDNN product every layer of the agents calls), the agents' updates "
        "through `make_agent` (batch 256, hidden 256×256, E = 5, obs 17, act 6, as on cheetah-run), "
        "environment steps for every task and replay sampling. Its comments state each update's "
        "FLOP count (matrix products only; backward at 2× forward for trained layers, 1× for layers "
        "only backpropagated through). `run.sh` runs it four times: OpenBLAS 1 thread, OpenBLAS 2, "
        "OpenBLAS 1 with glibc's allocator tuned (`MALLOC_MMAP_THRESHOLD_=32 MiB`, "
        "`MALLOC_TRIM_THRESHOLD_=256 MiB`, `MALLOC_TOP_PAD_=64 MiB`: exactly what "
        "`deep::configure_cpu_runtime` sets in `maxinfo deep train`), and that once more with the "
        "agents' products on torch::mm/bmm (`MAXINFO_SGEMM=torch`). Then `sac_update.py`, the same "
        "SAC update in PyTorch Python (CleanRL style) on Debian's python3-torch, the same libtorch, "
        "at 1 and 2 threads under both OpenBLAS settings. Updates are timed in real time; medians "
        "of 3 where the script repeats. `torch T, task K`: T libtorch intra-op threads, K agent "
        "threads (the second runs independent work: ε-MaxInfoSAC's second learner, the ensemble's "
        "gradient).", "",
        "### Updates per second, as `maxinfo deep train` runs them (OpenBLAS 1, allocator tuned)",
        "", f"The anchors, measured in the same process: the 256³ product at {fmt(dnnl)} GFLOP/s "
            f"(`dnnl_sgemm`) and {fmt(mm)} GFLOP/s (torch::mm), one thread; and PyTorch-Python's "
            "best setting, run by the same script.", ""]
    rows = []
    sac1 = tuned.get("BM_Update/sac/torch:1/task:1/real_time")
    for agent in AGENTS:
        for t, k in ((1, 1), (1, 2), (2, 1)):
            b = tuned.get(f"BM_Update/{agent}/torch:{t}/task:{k}/real_time")
            if not b:
                continue
            vs = b.get("vs_sac_flop_scaled")
            rows.append([agent.replace("_", "-"), f"torch {t}, task {k}",
                         f"{b['GFLOP_per_update']:.3f}", f"**{fmt(b['updates_per_s'])}**",
                         fmt(b["GFLOP/s"]), f"{b['GFLOP/s'] / dnnl:.2f}", f"{b['GFLOP/s'] / mm:.2f}",
                         f"{vs:.2f}" if vs is not None else "1", fmt(b["updates_per_s"] / 20)])
    pb = python_best(r)
    if pb:
        u, t, ob = pb
        ours = max(tuned[f"BM_Update/sac/torch:{t_}/task:{k_}/real_time"]["updates_per_s"]
                   for t_, k_ in ((1, 1), (1, 2), (2, 1))
                   if f"BM_Update/sac/torch:{t_}/task:{k_}/real_time" in tuned)
        fl = sac1["GFLOP_per_update"]
        rows.append([f"PyTorch-Python SAC (best: torch {t}, OpenBLAS {ob})", "", f"{fl:.3f}",
                     fmt(u), fmt(u * fl), f"{u * fl / dnnl:.2f}", f"{u * fl / mm:.2f}", "", ""])
    out.append(table(["agent", "threads", "GFLOP / update", "updates/s", "GFLOP/s",
                      "÷ dnnl_sgemm", "÷ torch::mm", "time ÷ (sac time × FLOP ratio)",
                      "agent steps/s at UTD 20"], rows, "ll" + "r" * 7))
    lines = ["- **agent steps/s at UTD 20** is updates/s ÷ 20: what `maxinfo deep train` reaches with "
             "20 updates per agent step (the default of redq, droq and their MaxInfo versions); "
             "the environment step and the replay sample (below) cost well under 1% of that."]
    redq = tuned.get("BM_Update/redq/torch:1/task:1/real_time")
    if redq and redq.get("vs_sac_flop_scaled") is not None:
        v = redq["vs_sac_flop_scaled"]
        lines.append(f"- **REDQ's update (N = 10, M = 2)** takes {v:.2f} times SAC's time scaled by "
                     f"their FLOP ratio ({redq['GFLOP_per_update']:.3f} against "
                     f"{sac1['GFLOP_per_update']:.3f} GFLOP; target ≤ 1.0: "
                     f"{'met' if v <= 1.0 else 'missed'}). Its critic step runs critic by "
                     "critic, each one's forward then backward while its activations are in cache "
                     "(`CriticEnsemble::backward_squared_error`, bit-identical to the batched "
                     "graph); the batched graph kept all 10 critics' activations (2.6 MB a layer) "
                     "at once. ReLU's backward is branch-free: the branch Eigen's select "
                     "compiled to mispredicted on about half the elements and took a quarter of "
                     "REDQ's update under perf.")
    if pb:
        lines.append(f"- **Our SAC against PyTorch-Python**, best against best: {fmt(ours)} / "
                     f"{fmt(u)} = **{ours / u:.2f}×** (target ≥ 1.5×: "
                     f"{'met' if ours / u >= 1.5 else 'missed'}).")
    else:
        lines.append("- PyTorch-Python was not measured: /usr/bin/python3 cannot import torch "
                     "(`scripts/setup.sh --bench`).")
    def pair(left, right, what, why):
        parts = []
        for agent in ("sac", "maxinfosac"):
            k = f"BM_Update/{agent}/torch:1/task:1/real_time"
            if k in left and k in right:
                x, y = left[k]["updates_per_s"], right[k]["updates_per_s"]
                parts.append(f"{agent} {fmt(x)} against {fmt(y)} updates/s ({x / y:.2f}×)")
        if parts:
            lines.append(f"- **{what}** (torch 1, task 1): " + "; ".join(parts) + ". " + why)
    pair(tuned, tmm, "oneDNN products against torch::mm/bmm", "Both are one thread per product.")
    pair(tuned, ob1, "Allocator tuned against glibc's default",
         "By default every free of the ensemble's multi-MB temporaries goes back to the kernel, "
         "and the next update page-faults on it.")
    pair(ob1, ob2, "OpenBLAS 1 thread against 2 (default allocator)",
         "The products are small (256 rows); `configure_cpu_runtime` sets one OpenBLAS thread "
         "and the oneDNN products are pinned to one thread, so results never depend on the "
         "thread count.")
    if sac1:
        lines.append("- The second core pays only where there is independent work "
                     "(`task 2`): SAC's update is a chain of dependent steps.")
    out += [""] + lines
    envs = {k.split("/")[1]: v for k, v in ob2.items() if k.startswith("BM_EnvStep/")}
    out += ["", "### Environment steps per second (random actions, resets included, one thread)",
            ""]
    out.append(table(["task", "steps/s"], [[n, fmt(b["steps_per_s"])] for n, b in envs.items()]))
    rs = ob2.get("BM_ReplaySample/real_time")
    fastest = max(b["updates_per_s"] for k, b in ob2.items() if k.startswith("BM_Update/"))
    fast_name = max(((b["updates_per_s"], k.split("/")[1]) for k, b in ob2.items()
                     if k.startswith("BM_Update/")))[1]
    slow_name, slow = min(((n, b["steps_per_s"]) for n, b in envs.items()), key=lambda x: x[1])
    out += ["", (f"Replay sampling of 256 transitions: {fmt(rs['samples_per_s'])} batches/s. "
                 if rs else "") +
            f"The slowest task ({slow_name}, {fmt(slow)} steps/s) steps **{slow / fastest:.0f}×** "
            f"faster than the fastest update of the same process ({fast_name.replace('_', '-')}, "
            f"{fmt(fastest)} updates/s; target ≥ 50×: {'met' if slow / fastest >= 50 else 'missed'})."
            + (" Below 50×: " + ", ".join(f"{n} ({b['steps_per_s'] / fastest:.0f}×)"
                                          for n, b in envs.items()
                                          if b["steps_per_s"] / fastest < 50)
               + "; MuJoCo's own step of these models (several physics steps per control step), "
               "against a 256-wide update (the official configs run humanoid and quadruped 1024 wide)."
               if slow / fastest < 50 else "")]
    modes = {1: "as the agent runs it (2B-row forward, B-row backward)",
             2: "autograd on all 2B rows", 0: "B rows with gradient plus B rows without"}
    mrows = [[c, how, f"{fmt(secs(tuned[k], 'real_time') * 1e3)} ms"] for c, how in modes.items()
             for k in [f"BM_EnsembleActorPass/mode:{c}/threads:1/real_time"] if k in tuned]
    if mrows:
        out += ["", "### The ensemble's actor-phase pass (`BM_EnsembleActorPass`, allocator tuned)",
                "", "The information gain at [π; π̄] and its action gradient, three ways:", ""]
        out.append(table(["mode", "what it runs", "time per pass"], mrows, "llr"))
    out += ["", "Design notes that code comments cite (their measurements are in the git history "
                "of this page): `FusedAdam` applies torch's Adam rule in one Eigen pass per "
                "parameter; every linear and batched-ensemble layer is an autograd function on "
                "`dnnl_sgemm` (deep/nets/gemm.hpp) that computes only the gradients the graph asks "
                "for; running the critic target beside the critic's forward pass on a second "
                "thread was measured no faster and removed; OpenBLAS on 2 threads changes results "
                "and is not used."]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Python: bench_python.py on the module of the ci preset.

def run_python(build, a):
    pybuild = a.python_build
    pp = os.path.join(pybuild, "python")
    argv = ["/usr/bin/python3", "benchmarks/python/bench_python.py", "--repeats", "5"]
    out = run_cmd(nice() + argv, env={"PYTHONPATH": pp})
    gp = re.search(r"python ([\d.]+) ms, C\+\+ ([\d.]+) ms, ratio ([\d.]+)", out)
    gr = re.search(r"python ([\d.]+) us/step, C\+\+ ([\d.]+) us/step, select \+ observe overhead "
                   r"(-?[\d.]+) us", out)
    write_result("python", {
        "page": {"command": display(argv, {"PYTHONPATH": relpath(pp)}), "machine": machine_info(),
                 "build": build_info(pybuild),
                 "versions": {"Python": subprocess.run(
                     ["/usr/bin/python3", "-c", "import platform; print(platform.python_version())"],
                     capture_output=True, text=True, check=False).stdout.strip()}},
        "gp_ucb": {"python_ms": float(gp[1]), "cpp_ms": float(gp[2]), "ratio": float(gp[3])},
        "greedy": {"python_us": float(gr[1]), "cpp_us": float(gr[2]), "overhead_us": float(gr[3])},
        "stdout": out.splitlines()})


def render_python(r):
    p, gp, gr = r["page"], r["gp_ucb"], r["greedy"]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only python   # runs:",
           p["command"], "```", "",
           "Each case alternates a fresh policy stepped from Python (`select(t)` then "
           "`observe(a, f[a] + z[t])`) with the same loop run in C++ by the module "
           "(`Policy._run_loop`), 5 times, and reports each one's minimum; both loops must play "
           "the same arms. The anchor of each row is the C++ loop of the same run.", ""]
    out.append(table(["case", "Python loop", "C++ loop", "Python ÷ C++ or overhead", "target"], [
        ["GP-UCB, K = 1000 arms in [0,1]², T = 1000", f"{fmt(gp['python_ms'])} ms",
         f"{fmt(gp['cpp_ms'])} ms", f"{gp['ratio']:.2f}×",
         f"≤ 1.5×: {'met' if gp['ratio'] <= 1.5 else 'missed'}"],
        ["greedy, K = 10 independent arms, T = 200 000", f"{gr['python_us']:.3f} µs/step",
         f"{gr['cpp_us']:.3f} µs/step", f"{gr['overhead_us']:.3f} µs",
         f"< 1 µs: {'met' if gr['overhead_us'] < 1 else 'missed'}"]], "lrrrl"))
    out += ["", "The overhead is the Python loop's whole cost beyond the C++ loop: the two calls, "
                "the loop, `f[a]` and `z[t]`. A GP-UCB step (argmax of μ + √β σ over 1000 arms and "
                "the data-form update, O(nK + n²)) dwarfs the calls, so that ratio is about 1 and "
                "moves with the machine's drift."]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Sweeps: sweep_bench.sh, and the rate table behind `sweep plan`'s estimate.

def code_rates():
    """The rates `sweep plan` multiplies by, read from the sources that hold them."""
    def grab(path, pattern, after=""):
        text = open(os.path.join(ROOT, path), encoding="utf-8").read()
        text = text[text.find(after):] if after and after in text else text
        m = re.search(pattern, text, re.S)
        if not m:
            sys.exit(f"performance_page: the rate /{pattern}/ is no longer in {path}; update "
                     "code_rates() in benchmarks/performance_page.py")
        return float(m[1])
    return {
        # the bandit estimate: `per_step = <continuous> ? C : F * std::max(1.0, arms / 500.0)`
        "bandit_finite_s": grab("experiments/cmd_bandit.cpp",
                                r"([0-9.]+e-?[0-9]+)\s*\*\s*std::max\(1\.0,\s*arms\s*/\s*500\.0\)",
                                "double per_step"),
        "bandit_continuous_s": grab("experiments/cmd_bandit.cpp",
                                    r"continuous[^?;]*\?\s*([0-9.]+e-?[0-9]+)", "double per_step"),
        "tabular_s": grab("experiments/cmd_tabular.cpp", r"return ([0-9.e-]+) \* horizon"),
        "deep_sac": grab("deep/agents/sac.cpp", r"\.steps_per_second = ([0-9.]+)"),
        "deep_default": grab("deep/agents/registry.hpp", r"double steps_per_second = ([0-9.]+);"),
    }


def run_sweeps(build, a):
    exe = os.path.join(build, "bin", "maxinfo")
    argv = ["bash", "benchmarks/sweeps/sweep_bench.sh", exe]
    out = run_cmd(nice() + argv)
    lines = scrub(out).splitlines()
    head = re.search(r"\((maxinfo [^)]*\)?[^)]*)\); (\d+) cores", lines[0])
    lines[0] = f"maxinfo: {relpath(exe)} ({head[1] if head else ''}); {head[2] if head else '?'} cores"
    # the rates of the estimate: one run each on one thread, CPU seconds.
    with tempfile.TemporaryDirectory() as t:
        cont = ["--config", "experiments/configs/bandit-hartmann6-continuous.yaml",
                "--set", "replicates=1", "--policies", "eps-maxinfo,gp-ucb"]
        c_argv = [exe, "bandit"] + cont + ["--threads", "1", "--quiet", "--out",
                                            os.path.join(t, "c")]
        c = timed(c_argv)
        t_argv = [exe, "tabular", "run", "--threads", "1", "--quiet", "--out",
                  os.path.join(t, "tab")]
        tab = timed(t_argv)
        tab_cfg = open(os.path.join(t, "tab", "config.yaml"), encoding="utf-8").read()
        c.pop("stdout")
    rates = {
        "continuous": {"command": "/usr/bin/time " + display(c_argv).replace(t, "$T"),
                       "cpu_s": c["user_s"] + c["sys_s"], "policy_steps": 2 * 200},
        "tabular": {"command": "/usr/bin/time " + display(t_argv).replace(t, "$T"),
                    "cpu_s": tab["user_s"] + tab["sys_s"],
                    "work": tabular_work(tab_cfg, tab["stdout"]), "stdout": scrub(tab["stdout"])},
    }
    write_result("sweeps", {"page": {"command": display(argv), "machine": machine_info(),
                                     "build": build_info(build)},
                            "stdout": lines, "rates": rates})


def tabular_work(cfg, stdout):
    """(agents, replicates, episodes, horizon) of a DeepSea `tabular run`, from its resolved
    config.yaml and the description line it prints (DeepSea's horizon is its N)."""
    flow = re.search(r"^agents:\s*\[(.*?)\]", cfg, re.M)
    if flow:
        agents = len([x for x in flow[1].split(",") if x.strip()])
    else:
        block = re.search(r"^agents:\s*\n((?:[ \t]*-.*\n|[ \t]+.*\n)*)", cfg, re.M)
        agents = len(re.findall(r"^[ \t]*-", block[1], re.M)) if block else 0
    rep = int(re.search(r"^replicates:\s*(\d+)", cfg, re.M)[1])
    eps = int(re.search(r"^episodes:\s*(\d+)", cfg, re.M)[1])
    n = re.search(r"deepsea N=(\d+)", stdout)
    return {"agents": agents, "replicates": rep, "episodes": eps,
            "horizon": int(n[1]) if n else None}


def render_sweeps(r):
    p, lines = r["page"], r["stdout"]
    text = "\n".join(lines)
    med = re.search(r"median ratio ([\d.]+).*two shell loops: ([\d.]+)", text)
    ovh = re.search(r"overhead (-?[\d.]+) ms per cell", text)
    cell = re.search(r"done cell.*: ([\d.]+) ms each", text)
    col = [(float(m[1]), int(m[2])) for m in
           re.finditer(r"collect over 500 cells, round \d: ([\d.]+) s, peak RSS (\d+) MB", text)]
    out = [f"Machine: {machine_line(p)}", "", "```sh", SELF + " --run --only sweeps   # runs:",
           p["command"], r["rates"]["continuous"]["command"], r["rates"]["tabular"]["command"],
           "```", "",
           "`sweep_bench.sh` measures, in one run: the local backend's parallel efficiency "
           "(8 CPU-bound bandit cells, K = 40, `--jobs 2` against `--jobs 1`, median of 3 "
           "alternating rounds) beside its anchor, the machine's own scaling (two plain shell "
           "loops of the same direct runs); the overhead of a cell beyond its own work (40 tiny "
           "cells through `sweep run` against the same 40 direct runs); and `sweep collect` over "
           "500 default-size bandit cells (one real cell, its sweep_result.json copied into the "
           "other 499, since collect reads nothing else); and the same collect with the aggregate "
           "across tasks over 500 made-up deep cells (5 tasks × 4 agents × 25 seeds).", ""]
    rows = []
    if med:
        rows.append(["local backend, CPU-bound cells: wall(`--jobs 2`) ÷ wall(`--jobs 1`) ≤ 0.55",
                     f"{med[1]} (the machine's own, two shell loops: {med[2]})",
                     "met" if float(med[1]) <= 0.55 else
                     ("missed; so did the machine itself" if float(med[2]) > 0.55 else "missed")])
    if ovh:
        rows.append(["per-cell overhead beyond the cell's own work < 50 ms",
                     f"{ovh[1]} ms per cell" + (f"; the fixed part, `sweep cell` on a done cell: "
                                                f"{cell[1]} ms" if cell else ""),
                     "met" if float(ovh[1]) < 50 else "missed"])
    if col:
        worst = max(s for s, _ in col)
        rows.append(["`sweep collect` over 500 default-size cells < 3 s, streaming",
                     f"{min(s for s, _ in col):.2f}–{worst:.2f} s, peak RSS "
                     f"{max(m for _, m in col)} MB", "met" if worst < 3 else "missed"])
    agg = [(float(m[1]), int(m[2])) for m in
           re.finditer(r"aggregate over 500 deep cells, round \d: ([\d.]+) s, peak RSS (\d+) MB",
                       text)]
    if agg:
        worst = max(s for s, _ in agg)
        rows.append(["`sweep collect` with the aggregate across tasks (2000 bootstrap resamples) "
                     "over 500 deep cells < 3 s",
                     f"{min(s for s, _ in agg):.2f}–{worst:.2f} s, peak RSS "
                     f"{max(m for _, m in agg)} MB", "met" if worst < 3 else "missed"])
    out.append(table(["target", "measured", "status"], rows, "lll"))
    out += ["", "Its output:", "", "```", text, "```"]
    # the rate table
    rates = code_rates()
    cont, tab = r["rates"]["continuous"], r["rates"]["tabular"]
    bd = load("bandit_default")
    deep = load("deep")
    w = tab["work"]
    agents, rep, eps, size = w["agents"], w["replicates"], w["episodes"], w["horizon"]
    tab_steps = agents * rep * eps * (size or 1)
    rows = []
    if bd:
        one = bd["runs"][0]
        meas = (one["user_s"] + one["sys_s"]) / (7 * 20 * 2000)
        rows.append(["bandit, finite arms", f"{fmt(rates['bandit_finite_s'] * 1e6)} µs per "
                     "policy-step at K = 500, scaled by K/500 (at least 1)",
                     f"{fmt(meas * 1e6)} µs", "the default `maxinfo bandit` on 1 thread (section "
                     "[The default `maxinfo bandit` run](#the-default-maxinfo-bandit-run)): user + "
                     "sys CPU ÷ (7 policies × 20 replicates × 2000 steps)"])
    rows.append(["bandit, continuous mode", f"{fmt(rates['bandit_continuous_s'] * 1e3)} ms per "
                 "policy-step", f"{fmt(cont['cpu_s'] / cont['policy_steps'] * 1e3)} ms",
                 "hartmann6, T = 200, 1000 candidates, refits every 10 steps: 1 replicate of 2 "
                 "policies (command above), CPU ÷ 400"])
    rows.append(["tabular run", f"{fmt(rates['tabular_s'] * 1e6)} µs per agent-episode-step",
                 f"{fmt(tab['cpu_s'] / tab_steps * 1e6)} µs",
                 f"the default `tabular run` (command above): CPU ÷ ({agents} agents × {rep} "
                 f"replicates × {eps} episodes × horizon {size})"])
    dm = ""
    if deep:
        tuned = gb_runs(deep["bench"]["ob1-malloc"])
        s = tuned.get("BM_Update/sac/torch:1/task:1/real_time")
        mi = tuned.get("BM_Update/maxinfosac/torch:1/task:2/real_time")
        if s and mi:
            dm = (f"updates/s, an upper bound (section [Deep](#deep)): sac {fmt(s['updates_per_s'])}, "
                  f"maxinfosac {fmt(mi['updates_per_s'])}")
    rows.append(["deep train", f"sac {fmt(rates['deep_sac'])}, the ensemble agents "
                 f"{fmt(rates['deep_default'])} agent steps/s", dm or "–",
                 "the agents' registry entries (`AgentInfo::steps_per_second`, docs/deep.md); "
                 "an agent step is an environment step plus its updates"])
    out += ["", "### The rate table behind `sweep plan`'s estimate", "",
            "`sweep plan` multiplies each cell's work by these rates "
            "(`Experiment::estimate_cpu_seconds`) and labels the total as an estimate. The first "
            "column is what the code holds (read from experiments/cmd_bandit.cpp, "
            "experiments/cmd_tabular.cpp and deep/agents/ by this script); the second is the same "
            "rate measured in this run.", ""]
    out.append(table(["experiment", "rate in the code (one core)", "measured here", "from"], rows,
                     "llrl"))
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Library and CI: no --run.

def render_library(_):
    return "\n".join([
        "Two tools for library-wide changes, each comparing two builds you name; they keep no "
        "standing figures, so this section has no table. Run the two sides interleaved (old, new, "
        "old, …), since the machines drift by more than the changes they judge.", "",
        "```sh",
        "# whole commands, interleaved over ROUNDS, each with --threads 1: the default `maxinfo "
        "bandit`,",
        "# the default `maxinfo tabular run`, and 600 steps of maxinfosac on pendulum-swingup "
        "(steps/s)",
        "bash benchmarks/library/before_after.sh OLD_BIN_DIR NEW_BIN_DIR [ROUNDS]",
        "# per-benchmark new/old of two Google Benchmark JSON outputs (median aggregates when "
        "present), and the summary",
        "B/benchmarks/bench_bandits --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \\",
        "  --benchmark_out=bb-SIDE.json --benchmark_out_format=json",
        "python3 benchmarks/library/ratios.py OLD.json NEW.json",
        "```", "",
        "What past comparisons found, kept because code comments cite this section (the figures "
        "are in the git history of this page, `git log -p docs/performance.md`):", "",
        "- `argmax_random_tie` out of line in `maxinfo_core` made the greedy and ε steps of "
        "bench_bandits measurably slower; it is an inline function in core/argmax.hpp.",
        "- `KlUcbArgmax::select` ran slower per kl-ucb step when it began 16 bytes past a 64-byte "
        "boundary than on one, with the same machine code; it is marked `[[gnu::aligned(64)]]` "
        "(bandits/policies.cpp).",
        "- The PIC build of the ci preset (`-DMAXINFO_PYTHON=ON`) showed no difference the "
        "machine's noise could resolve; the release preset is not PIC."])


def render_ci(r):
    cols = r["columns"]
    out = ["`bash scripts/test.sh` is the README's test command and what `.ci/run` runs. It prints "
           "this table at its end (`== test.sh: time per phase`); the phases are its functions "
           "(`build_ci`, `test_ci`, …). It is not re-run by `--run` (about 40 minutes on 2 cores); "
           "a new column comes from its log:", "", "```sh",
           "bash scripts/test.sh 2>&1 | tee test.log",
           SELF + " --ci-phases test.log --label 'fresh clone of COMMIT, 2-core machine idle'",
           "```", "", "Seconds per phase:", ""]
    names = [ph["phase"] for ph in r["phases"]]
    rows = [[ph["phase"]] + [str(s) if s is not None else "–" for s in ph["seconds"]]
            for ph in r["phases"]]
    tot = [sum(ph["seconds"][i] or 0 for ph in r["phases"]) for i in range(len(cols))]
    rows.append(["**total**"] + [f"**{t}** ({t // 60} min {t % 60} s)" for t in tot])
    out.append(table(["phase"] + [c["label"] for c in cols], rows))
    if len(cols) >= 2 and tot[0]:
        out += ["", f"The last column is {pct(1 - tot[-1] / tot[0])} shorter than the first "
                    f"(target: the whole run under 40 minutes on a fresh 2-core machine: "
                    f"{'met' if tot[-1] < 2400 else 'missed'} in the last)."]
    out += ["", "### The cuts, and where the time goes", "",
            "Measured one translation unit at a time with nothing else running (its command from "
            "`build/ci/compile_commands.json`, under `/usr/bin/time -f %e`, as it is and with `-g` "
            "replaced); the figures are in the git history of this page.", ""]
    out += [f"- {c}" for c in r["cuts"]]
    return "\n".join(out)


def import_ci_phases(log, label):
    text = open(log, encoding="utf-8", errors="replace").read()
    block = text.rsplit("== test.sh: time per phase", 1)
    if len(block) != 2:
        sys.exit(f"performance_page: no '== test.sh: time per phase' table in {log}")
    found = {}
    for line in block[1].splitlines():
        m = re.match(r"\s+(.+?)\s+(\d+) s", line)
        if m and m[1] != "total":
            found[m[1]] = int(m[2])
    r = load("ci_phases")
    names = [ph["phase"] for ph in r["phases"]]
    for n in found:
        if n not in names:
            r["phases"].append({"phase": n, "seconds": [None] * len(r["columns"])})
    r["columns"].append({"label": label})
    for ph in r["phases"]:
        ph["seconds"].append(found.get(ph["phase"]))
    # The first column (the run before the cuts) stays as the baseline, beside the last two.
    if len(r["columns"]) > 3:
        r["columns"] = r["columns"][:1] + r["columns"][-2:]
        for ph in r["phases"]:
            ph["seconds"] = ph["seconds"][:1] + ph["seconds"][-2:]
    write_result("ci_phases", r)


# ---------------------------------------------------------------------------------------------
# The page.

SECTIONS = [
    # (id, title, results file or None, renderer, runner)
    ("gp", "GP core", "gp", render_gp, run_gp),
    ("gp_cli", "Fitting hyperparameters (`maxinfo gp`)", "gp_cli", render_gp_cli, run_gp_cli),
    ("bandits", "Bandits", "bandits", render_bandits, run_bandits),
    ("bandit_default", "The default `maxinfo bandit` run", "bandit_default",
     render_bandit_default, run_bandit_default),
    ("tabular", "Tabular", "tabular", render_tabular, run_tabular),
    ("deep", "Deep", "deep", render_deep, run_deep),
    ("python", "Python", "python", render_python, run_python),
    ("sweeps", "Sweeps", "sweeps", render_sweeps, run_sweeps),
    ("library", "Library", None, render_library, None),
    ("ci", "CI time breakdown", "ci_phases", render_ci, None),
]

WHAT = {
    "gp": "`benchmarks/gp/bench_gp.cpp`: the incremental GP update against a full refit, "
          "prediction at K arms, a 1000-step GP-UCB loop with the `PosteriorCache` against one "
          "that refits every step (ours and scikit-learn's), memory bandwidth and footprint.",
    "gp_cli": "`maxinfo gp`: fitting a GP's hyperparameters by marginal likelihood from the CLI, "
              "on 1 and 2 threads.",
    "bandits": "`benchmarks/bandits/bench_bandits.cpp`: the per-step cost of every bandit policy, "
               "kernel policies in both belief representations and independent-arm policies.",
    "bandit_default": "`benchmarks/bandits/default_run.sh`: wall time and peak memory of the "
                      "default `maxinfo bandit` run (the demo's job).",
    "tabular": "`benchmarks/tabular/bench_tabular.cpp`: a soft value iteration sweep against a "
               "streaming pass over the same bytes.",
    "deep": "`benchmarks/deep/run.sh` (`bench_deep.cpp`, `sac_update.py`): the deep agents' "
            "updates per second against the sgemm rate and PyTorch-Python, environment steps, "
            "replay sampling.",
    "python": "`benchmarks/python/bench_python.py`: policies stepped from Python against the same "
              "loop in C++.",
    "sweeps": "`benchmarks/sweeps/sweep_bench.sh`: `maxinfo sweep`'s parallel efficiency, per-cell "
              "overhead and collect; and the rates `sweep plan` estimates with.",
    "library": "`benchmarks/library/`: before/after comparisons of two builds.",
    "ci": "`scripts/test.sh`: the test command's time per phase.",
}


def render():
    out = ["# Performance", "",
           "<!-- Generated by `python3 benchmarks/performance_page.py` from benchmarks/results/*.json;"
           " do not edit by hand (ctest docs.performance_page checks it). -->", "",
           "A reference page: one section per benchmark, each with what it measures, the command "
           "that produced its figures, the figures of its latest run and the machine it ran on. "
           "Every table is rendered by `python3 benchmarks/performance_page.py` from the raw "
           "results in benchmarks/results/; `python3 benchmarks/performance_page.py --run --only "
           "SECTION` measures a section again (`--help` for the options). Machines differ and are "
           "noisy, so each table carries a ratio against an anchor measured in the same run "
           "(the memory bound, the sgemm rate, scikit-learn, PyTorch-Python, the C++ loop, the "
           "machine's own scaling); compare those ratios, not absolute figures across sections "
           "or machines. In the commands, `$T` is a fresh temporary folder. Earlier figures: "
           "`git log -p docs/performance.md benchmarks/results`.", "",
           "Two notes on every build here: the `release` preset compiles for `-march=x86-64-v3` "
           "(AVX2 + FMA), not `-march=native` (docs/architecture.md says why), so Eigen does not "
           "use a CPU's AVX-512; and Debian's Google Benchmark prints `Library was built as "
           "DEBUG`, which is about its own build, not the code under test.", ""]
    out += ["| section | what it measures |", "|---|---|"]
    for sid, title, _, _, _ in SECTIONS:
        anchor = re.sub(r"[^a-z0-9 -]", "", title.lower()).replace(" ", "-")
        out.append(f"| [{title}](#{anchor}) | {WHAT[sid]} |")
    out.append("")
    for sid, title, res, rend, _ in SECTIONS:
        out += [f"## {title}", ""]
        if res is None:
            out.append(rend(None))
        else:
            r = load(res)
            if r is None:
                out.append(f"Not measured yet: `{SELF} --run --only {sid}`.")
            else:
                if r.get("carried"):
                    out += [f"> {r['carried']}", ""]
                out.append(rend(r))
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if the page is stale")
    mode.add_argument("--run", action="store_true", help="run the benchmarks, then render")
    mode.add_argument("--ci-phases", metavar="LOG", help="import test.sh's phase table")
    mode.add_argument("--sklearn-loop", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--label", help="the column label for --ci-phases")
    ap.add_argument("--only", help="comma-separated sections for --run (default: all)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"),
                    help="build folder of the benchmarks and maxinfo (default build/release)")
    ap.add_argument("--python-build", default=os.path.join(ROOT, "build", "ci"),
                    help="build folder of the Python module (default build/ci)")
    ap.add_argument("--min-time", type=float, default=0.1, help="--benchmark_min_time (s)")
    ap.add_argument("--deep-min-time", type=float, default=0.3, help="run.sh's BENCH_MIN_TIME")
    ap.add_argument("--py-seconds", type=float, default=2, help="run.sh's PY_SECONDS")
    ap.add_argument("--page", default=PAGE, help="the page to write or check")
    a = ap.parse_args()
    if a.sklearn_loop:
        exec(compile(SKLEARN_LOOP, "sklearn_loop", "exec"), {"__name__": "sklearn_loop"})
        return 0
    if a.ci_phases:
        if not a.label:
            ap.error("--ci-phases needs --label")
        import_ci_phases(a.ci_phases, a.label)
    if a.run:
        only = a.only.split(",") if a.only else [s[0] for s in SECTIONS if s[4]]
        known = {s[0]: s for s in SECTIONS}
        for sid in only:
            if sid not in known or known[sid][4] is None:
                ap.error(f"--only: no runnable section '{sid}' "
                         f"(runnable: {', '.join(s[0] for s in SECTIONS if s[4])})")
        for sid in only:
            print(f"== {sid}", file=sys.stderr, flush=True)
            known[sid][4](a.build, a)
    page = render()
    if a.check:
        committed = open(a.page, encoding="utf-8").read() if os.path.exists(a.page) else ""
        if committed != page:
            sys.stdout.writelines(difflib.unified_diff(
                committed.splitlines(True), page.splitlines(True),
                f"{relpath(a.page)} (committed)", "rendered from benchmarks/results"))
            print(f"\n{relpath(a.page)} is stale: run `{SELF}` and commit it", file=sys.stderr)
            return 1
        return 0
    with open(a.page + ".tmp", "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(a.page + ".tmp", a.page)
    print(f"wrote {relpath(a.page)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
