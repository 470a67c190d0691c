#!/usr/bin/env python3
"""Every dm_control task of `maxinfo list envs` on our MJCF against dm_control's own XML
(`maxinfo deep compare-model`: the same seeds and actions side by side), as the markdown table
of docs/deep.md.

  usage: scripts/compare_dm_control.py MAXINFO_BINARY SUITE_DIR [--episodes N]
SUITE_DIR is a dm_control checkout's dm_control/suite (DOMAIN.xml beside common/). Exit 0 when
every task agrees to the last digit, 1 when any differs, 2 on a bad argument."""
import argparse
import os
import re
import subprocess
import sys


def dm_control_tasks(binary):
    """(task, domain) of each registered task whose source is dm_control."""
    out = subprocess.run([binary, "list", "envs", "--markdown"], capture_output=True, text=True,
                         check=True).stdout
    tasks = []
    for row in out.splitlines():
        m = re.match(r"\| `([^`]+)` \| dm_control (\S+) ", row)
        if m:
            tasks.append((m.group(1), m.group(2)))
    return tasks


def compare(binary, task, xml, episodes):
    """(exit code, largest difference, our returns, theirs) of compare-model on task."""
    r = subprocess.run([binary, "deep", "compare-model", "--env", task, "--model", xml,
                        "--episodes", str(episodes)], capture_output=True, text=True, check=False)
    if r.returncode not in (0, 1):
        sys.exit(f"compare_dm_control: {task}: {r.stderr.strip() or r.stdout.strip()}")
    ours, theirs, worst = [], [], 0.0
    for m in re.finditer(r"return (\S+) vs (\S+), max \|difference\| (\S+)", r.stdout):
        ours.append(float(m.group(1)))
        theirs.append(float(m.group(2)))
        worst = max(worst, float(m.group(3)))
    return r.returncode, worst, ours, theirs


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("binary")
    p.add_argument("suite")
    p.add_argument("--episodes", type=int, default=3)
    a = p.parse_args()
    if not os.path.isdir(os.path.join(a.suite, "common")):
        p.error(f"SUITE_DIR {a.suite}: expected dm_control/suite with DOMAIN.xml and common/")
    print(f"| task | dm_control file | episodes of 1000 steps | max \\|difference\\| | "
          f"mean return, ours | mean return, dm_control's XML |")
    print("|---|---|---|---|---|---|")
    failed = 0
    for task, domain in dm_control_tasks(a.binary):
        xml = os.path.join(a.suite, domain + ".xml")
        code, worst, ours, theirs = compare(a.binary, task, xml, a.episodes)
        failed += code != 0
        print(f"| `{task}` | `{domain}.xml` | {len(ours)} | {worst:g} | "
              f"{sum(ours) / len(ours):.4f} | {sum(theirs) / len(theirs):.4f} |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
