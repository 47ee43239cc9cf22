#!/usr/bin/python3
"""Aggregates scripts/analysis/ablations.sh's runs into Markdown (stdout):
test success per stage as mean ± sd over seeds, every comparison on the same
seeds. Usage: ablations.py OUT_DIR SEED..."""
import json
import statistics
import sys
from pathlib import Path


def test_of(path):
    try:
        return json.loads(path.read_text())["test"]
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"ablations.py: {path}: {e}")


def fmt(values):
    if not values:
        return "—"
    mean = 100 * statistics.mean(values)
    sd = 100 * statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{mean:.1f} ± {sd:.1f}%"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    seeds = sys.argv[2:]

    def stage(variant, name, key="success_rate"):
        return [test_of(out / f"{variant}-s{s}" / "double_bp_q" / name / "summary.json")[key]
                for s in seeds]

    print(f"Seeds {', '.join(seeds)}; 1000 test maps per run; Double BP Q with "
          "configs/paper/ (Tables 2-5), mean ± sd of test success over seeds.\n")
    print("## PER against uniform replay\n")
    print("| stage | PER proportional (eq. 10) | PER rank (eq. 11) | uniform |")
    print("|---|---|---|---|")
    for name in ["empty", "sparse", "dense", "special"]:
        print(f"| {name} | {fmt(stage('per', name))} | {fmt(stage('per_rank', name))} "
              f"| {fmt(stage('uniform', name))} |")
    print("\n## Table 1 rules against no rules, on special maps\n")
    print("| special stage | success | collision | deadlock |")
    print("|---|---|---|---|")
    for label, variant in [("mask: table1 (paper)", "per"), ("mask: none", "no_rules")]:
        print(f"| {label} | {fmt(stage(variant, 'special'))} "
              f"| {fmt(stage(variant, 'special', 'collision_rate'))} "
              f"| {fmt(stage(variant, 'special', 'deadlock_rate'))} |")
    print("\n## Transfer against training from scratch, on dense maps\n")
    scratch = [test_of(out / f"scratch_dense-s{s}" / "summary.json")["success_rate"]
               for s in seeds]
    print("| dense stage | success |")
    print("|---|---|")
    print(f"| empty → sparse → dense (transfer) | {fmt(stage('per', 'dense'))} |")
    print(f"| random initialisation | {fmt(scratch)} |")
    print("\nPer seed (success):\n")
    print("| run | " + " | ".join(f"seed {s}" for s in seeds) + " |")
    print("|---|" + "---|" * len(seeds))
    for variant in ["per", "per_rank", "uniform", "no_rules"]:
        for name in ["empty", "sparse", "dense", "special"]:
            if variant == "no_rules" and name not in ("special",):
                continue
            vals = stage(variant, name)
            print(f"| {variant} {name} | " + " | ".join(f"{100 * v:.1f}%" for v in vals) + " |")
    print("| scratch dense | " + " | ".join(f"{100 * v:.1f}%" for v in scratch) + " |")


if __name__ == "__main__":
    main()
