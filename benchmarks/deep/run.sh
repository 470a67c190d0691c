#!/usr/bin/env bash
# The deep module's CPU benchmarks in one invocation: builds bench_deep (release
# preset), runs it with OPENBLAS_NUM_THREADS=1 and =2 (libtorch's Debian build calls OpenBLAS for
# its matrix products, and OpenBLAS keeps its own thread pool, which torch::set_num_threads does
# not size), runs sac_update.py (the same SAC update in PyTorch Python) and prints a summary.
#
# Usage: benchmarks/deep/run.sh            (about 4-6 minutes on 2 cores after the build)
# Environment: BENCH_MIN_TIME (default 1 s per benchmark), PY_SECONDS (default 3 s per
# variant and thread count), BENCH_OUT (default: a fresh mktemp -d; the JSON and logs stay there),
# PYTHON (default /usr/bin/python3, Debian's interpreter, which sees python3-torch).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${BENCH_OUT:-$(mktemp -d /tmp/bench-deep.XXXXXX)}"
min_time="${BENCH_MIN_TIME:-1}"
py_seconds="${PY_SECONDS:-3}"
python="${PYTHON:-/usr/bin/python3}"
bin="$root/build/release/benchmarks/bench_deep"
mkdir -p "$out"

cd "$root"
bash scripts/setup.sh --bench
cmake --preset release >"$out/configure.log"
cmake --build build/release -j2 --target bench_deep

echo "date:   $(date -u)"
echo "nproc:  $(nproc)"
echo "cpu:    $(lscpu | grep 'Model name' | sed 's/Model name: *//')"
echo "output: $out"

# The update benchmarks at both OpenBLAS thread counts, then once more at one OpenBLAS thread with
# glibc malloc told to keep freed memory (no mmap for blocks under 32 MiB, no trimming): by
# default glibc hands the multi-MiB ensemble temporaries back to the kernel on every free, and each
# update then pays a page fault per 4 KiB when it touches them again. Matmul runs first in each
# process (the vs_matmul counters use the matmul rate of the same process and thread count).
malloc_env=(MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 MALLOC_TOP_PAD_=67108864)
run_bench() {  # run_bench TAG FILTER REPETITIONS ENV...
  local tag=$1 filter=$2 reps=$3
  shift 3
  echo "== bench_deep [$tag] $*; load before: $(uptime)"
  env "$@" /usr/bin/time -o "$out/time_$tag.txt" -f '%e s wall, %R minor page faults' \
    "$bin" --benchmark_min_time="$min_time" --benchmark_filter="$filter" \
    --benchmark_repetitions="$reps" \
    --benchmark_out="$out/bench_$tag.json" --benchmark_out_format=json \
    --benchmark_counters_tabular=true | tee "$out/bench_$tag.txt"
  echo "bench_deep [$tag]: $(cat "$out/time_$tag.txt")"
}
updates='BM_Matmul|BM_Update|BM_EnsembleActorPass'
run_bench ob1 "$updates" 1 OPENBLAS_NUM_THREADS=1
run_bench ob2 '.*' 1 OPENBLAS_NUM_THREADS=2  # environments and replay sampling once: no BLAS there
# What maxinfo deep train runs: three repetitions, medians reported (the machine is shared).
run_bench ob1-malloc "$updates" 3 OPENBLAS_NUM_THREADS=1 "${malloc_env[@]}"
# The same with the agents' products on torch::mm/bmm (OpenBLAS) instead of oneDNN: what the
# oneDNN path (deep/nets/gemm.hpp) gains, measured in this run.
run_bench torchmm 'BM_Matmul|BM_Update/(sac|maxinfosac)/torch:1/task:1' 3 \
  OPENBLAS_NUM_THREADS=1 MAXINFO_SGEMM=torch "${malloc_env[@]}"

py_ok=0
if "$python" -c 'import torch' 2>/dev/null; then
  for ob in 1 2; do
    echo "load before sac_update.py OPENBLAS_NUM_THREADS=$ob: $(uptime)"
    OPENBLAS_NUM_THREADS=$ob "$python" "$root/benchmarks/deep/sac_update.py" \
      --seconds "$py_seconds" | sed "s/^python_sac /python_sac openblas=$ob /" \
      | tee "$out/python_ob$ob.txt"
  done
  py_ok=1
else
  echo "sac_update.py: $python cannot import torch (apt-get install python3-torch); skipped"
fi
echo "load after: $(uptime)"

"$python" - "$out" "$py_ok" <<'EOF'
import json, re, sys
out, py_ok = sys.argv[1], sys.argv[2] == "1"
tags = {"ob1": "OPENBLAS_NUM_THREADS=1", "ob2": "OPENBLAS_NUM_THREADS=2",
        "ob1-malloc": "OPENBLAS_NUM_THREADS=1 + glibc malloc tuned (no trim/mmap)",
        "torchmm": "as ob1-malloc, agents' products on torch::mm/bmm (MAXINFO_SGEMM=torch)"}
default_tags = ["ob1", "ob2"]  # default malloc: the configurations the other programs run in

def load(tag):
    # single runs as they are; repeated runs by their median (name without the _median suffix)
    with open(f"{out}/bench_{tag}.json") as f:
        bench = json.load(f)["benchmarks"]
    medians = {b["run_name"]: b for b in bench if b.get("aggregate_name") == "median"}
    if medians:
        return medians
    return {b["name"]: b for b in bench if b.get("run_type") == "iteration"}

runs = {tag: load(tag) for tag in tags}
agents = ["sac", "maxinfosac", "eps_maxinfosac", "sac_intrinsic"]
print("\n==================== summary ====================")
for tag, what in tags.items():
    r = runs[tag]
    print(f"-- {what}  ({open(f'{out}/time_{tag}.txt').read().strip()})")
    for t in (1, 2):
        m = r.get(f"BM_Matmul/threads:{t}/real_time")
        if m:
            print(f"   matmul 256^3, torch threads={t}: {m['GFLOP/s']:.1f} GFLOP/s")
    d = r.get("BM_MatmulDnnl/real_time")
    if d and "GFLOP/s" in d:
        print(f"   matmul 256^3 via dnnl_sgemm (the agents' products): {d['GFLOP/s']:.1f} GFLOP/s")
    for a in agents:
        for t, k in ((1, 1), (1, 2), (2, 1)):
            b = r.get(f"BM_Update/{a}/torch:{t}/task:{k}/real_time")
            if not b:
                continue
            extra = (f", time/(sac_time*flops/flops_sac) {b['vs_sac_flop_scaled']:.2f}"
                     if "vs_sac_flop_scaled" in b else "")
            print(f"   {a:15s} torch={t} task={k}: {b['updates_per_s']:7.1f} updates/s, "
                  f"{b['GFLOP_per_update']:.3f} GFLOP/update, {b['GFLOP/s']:5.1f} GFLOP/s, "
                  f"achieved/torch::mm {b.get('vs_matmul', float('nan')):.2f}, "
                  f"achieved/dnnl {b.get('vs_dnnl', float('nan')):.2f}{extra}")
    hows = {1: "2B forward, B backward (as maxinfosac)", 2: "2B forward, autograd 2B backward",
            0: "B with grad + B no-grad"}
    for c, how in hows.items():
        b = r.get(f"BM_EnsembleActorPass/mode:{c}/threads:1/real_time")
        if b:
            print(f"   ensemble actor-phase IG + grad, {how:38s}: {b['real_time']:6.2f} ms")

def best(agent, tags_):
    return max((runs[tag][k]["updates_per_s"], f"torch {t}, task {j}", tag) for tag in tags_
               for t, j in ((1, 1), (1, 2), (2, 1))
               for k in [f"BM_Update/{agent}/torch:{t}/task:{j}/real_time"] if k in runs[tag])

print("-- best C++ configuration per agent, default malloc (and with malloc tuned)")
for a in agents:
    u, t, tag = best(a, default_tags)
    um, tm, _ = best(a, ["ob1-malloc"])
    print(f"   {a:15s}: {u:7.1f} updates/s ({t}, {tags[tag]});  "
          f"malloc tuned: {um:7.1f} ({tm}), x{um / u:.2f}")

print("-- oneDNN products vs torch::mm/bmm products (torch 1, task 1, malloc tuned, medians)")
for a in ("sac", "maxinfosac"):
    k = f"BM_Update/{a}/torch:1/task:1/real_time"
    if k in runs["ob1-malloc"] and k in runs["torchmm"]:
        d, t = runs["ob1-malloc"][k]["updates_per_s"], runs["torchmm"][k]["updates_per_s"]
        print(f"   {a:15s}: {d:7.1f} vs {t:7.1f} updates/s, x{d / t:.2f}")

if py_ok:
    py_best = None
    for ob in (1, 2):
        for line in open(f"{out}/python_ob{ob}.txt"):
            m = re.search(r"threads=(\d+) updates_per_s=([\d.]+) actor_grad_updates_per_s=([\d.]+)", line)
            if m:
                t, u, ug = int(m[1]), float(m[2]), float(m[3])
                if py_best is None or u > py_best[0]:
                    py_best = (u, ug, t, ob)
    u, ug, t, ob = py_best
    cu = best("sac", default_tags)[0]
    ct = best("sac", ["ob1-malloc"])
    print(f"   C++/Python sac ratio, C++ as maxinfo deep train runs it (OpenBLAS 1, malloc tuned, "
          f"best of {ct[1]}): {ct[0] / u:.2f}")
    print(f"   python sac (CleanRL)  : {u:7.1f} updates/s (torch threads={t}, "
          f"OPENBLAS_NUM_THREADS={ob}); with autograd.grad for the actor there: {ug:.1f}")
    print(f"   C++/Python sac ratio (best vs best, default malloc): {cu / u:.2f}")

envs = {k.split("/")[1]: v for k, v in runs["ob2"].items() if k.startswith("BM_EnvStep/")}
print("-- environment steps/s (random actions, resets included)")
for name, b in envs.items():
    print(f"   {name:26s}: {b['steps_per_s']:11.0f} steps/s")
s = runs["ob2"].get("BM_ReplaySample/real_time")
if s:
    print(f"   replay sample (B=256)     : {s['samples_per_s']:11.0f} samples/s")
if envs:
    slow_name, slow = min(((n, b["steps_per_s"]) for n, b in envs.items()), key=lambda x: x[1])
    fast_agent = max(agents, key=lambda a: best(a, default_tags)[0])
    fu = best(fast_agent, default_tags)[0]
    print(f"   slowest env step rate / fastest update rate: {slow:.0f} ({slow_name}) / "
          f"{fu:.1f} ({fast_agent}) = {slow / fu:.0f}")
EOF
