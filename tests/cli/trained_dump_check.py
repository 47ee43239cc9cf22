#!/usr/bin/env python3
"""ctest driver: trains a tiny config with `qplan train`, dumps greedy test
episodes with `qplan eval --dump-episodes`, and replays every one with
scripts/verify_episodes.py, which must accept them all and verify at least
one success (a dump without successes would check too little)."""
import argparse
import os
import re
import shutil
import subprocess
import sys

TINY_TRAINING = {
    # Enough episodes that the greedy policy reaches some goals (a few tenths of a second).
    "episodes": "100",
    "start_step": "200",
    "batch_size": "32",
    "learn_step": "10",
    "eval_episodes": "5",
    "test_episodes": "20",
}


def tiny_config(paper_config):
    with open(paper_config, encoding="utf-8") as f:
        lines = f.read().splitlines()
    done = set()
    out = []
    for line in lines:
        m = re.match(r"^  (\w+):", line)
        if m and m.group(1) in TINY_TRAINING and m.group(1) not in done:
            out.append("  %s: %s" % (m.group(1), TINY_TRAINING[m.group(1)]))
            done.add(m.group(1))
        else:
            out.append(line)
    missing = set(TINY_TRAINING) - done
    if missing:
        sys.exit("trained_dump_check: %s has no training keys %s" % (paper_config, sorted(missing)))
    return "\n".join(out) + "\n"


def run(command):
    print("+ " + " ".join(command), flush=True)
    env = dict(os.environ)
    env.pop("QPLAN_PLUGIN_PATH", None)  # only the build tree's plugins
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    sys.stdout.write(result.stdout)
    sys.stdout.write(result.stderr)
    return result


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--qplan", required=True)
    p.add_argument("--verifier", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--episodes", default="50")
    args = p.parse_args()

    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    config = os.path.join(args.work, "tiny.yaml")
    with open(config, "w", encoding="utf-8") as f:
        f.write(tiny_config(args.config))
    out = os.path.join(args.work, "run")
    if run([args.qplan, "train", config, "--out", out, "--quiet"]).returncode != 0:
        return 1
    weights = os.path.join(out, "weights.qpw")
    # The configuration trained on, and the same weights under the other
    # corner-cutting rule, so that the verifier's forbid rule meets qplan's
    # (on obstacle-free maps the two rules agree; this bites once a generator
    # with obstacles exists).
    variants = [("allow", [], True),
                ("forbid", ["--set", "environment.corner_cutting=forbid"], False)]
    for name, extra, need_success in variants:
        dump = os.path.join(args.work, "episodes_%s.jsonl" % name)
        if run([args.qplan, "eval", config, "--weights", weights, "--episodes", args.episodes,
                "--seed", "3", "--dump-episodes", dump] + extra).returncode != 0:
            return 1
        result = run([sys.executable, args.verifier, dump, "--verbose"])
        if result.returncode != 0:
            print("trained_dump_check: the verifier rejected qplan's own %s dump" % name)
            return 1
        m = re.search(r"^(\d+) episodes, (\d+) successes verified, (\d+) failed$",
                      result.stdout, re.M)
        if not m:
            print("trained_dump_check: no summary line from the verifier")
            return 1
        episodes, successes, failed = (int(g) for g in m.groups())
        if episodes != int(args.episodes) or failed != 0:
            print("trained_dump_check: expected %s episodes and 0 failures" % args.episodes)
            return 1
        if need_success and successes == 0:
            print("trained_dump_check: no successful episode to verify")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
