#!/usr/bin/env python3
"""ctest driver for the run folder rules of `qplan train` (docs/reliability.md,
"Run folders and exact resume"): a non-empty --out is refused, --overwrite
never touches a folder without a qplan manifest and keeps a user's other
files, a bad config creates nothing, run.json records the run and its state
(complete, failed with the exit code), and --resume refuses another config or
a complete run."""
import argparse
import json
import os
import shutil
import subprocess
import sys

FAILURES = []


def qplan(args, *extra):
    cmd = [args.qplan, "train", args.config, "--quiet"]
    for s in args.set:
        cmd += ["--set", s]
    cmd += list(extra)  # after the tiny budget, so that its --set wins
    e = dict(os.environ)
    e.pop("QPLAN_PLUGIN_PATH", None)
    r = subprocess.run(cmd, capture_output=True, text=True, env=e)
    return r


def expect(cond, what, r=None):
    if not cond:
        FAILURES.append(what + ("" if r is None else "\n  exit %d, stderr: %s" % (r.returncode, r.stderr)))


def manifest(folder):
    with open(os.path.join(folder, "run.json"), encoding="utf-8") as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--qplan", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--set", action="append", default=[])
    args = p.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)

    # A bad config writes nothing: the folder is not even created.
    bad = os.path.join(args.work, "bad")
    r = qplan(args, "--out", bad, "--set", "training.episodes=-3")
    expect(r.returncode == 2 and not os.path.exists(bad), "bad config: exit 2 and no folder", r)

    # A fresh run: manifest complete, with the documented fields.
    run = os.path.join(args.work, "run")
    r = qplan(args, "--out", run)
    expect(r.returncode == 0, "fresh run exits 0", r)
    m = manifest(run)
    for key in ("qplan_version", "plugin_abi", "command", "config_hash", "plugins", "state"):
        expect(key in m, "run.json has " + key)
    expect(m.get("state") == "complete", "run.json state complete")
    expect(len(m.get("plugins", [])) >= 3 and all("version" in x and "path" in x for x in m["plugins"]),
           "run.json lists the plugins with versions and paths")
    expect(not os.path.exists(os.path.join(run, "checkpoint.json")), "no checkpoint after completing")

    # The same --out again: refused, naming the folder and what is in it; nothing changes.
    with open(os.path.join(run, "weights.qpw"), "rb") as f:
        weights = f.read()
    r = qplan(args, "--out", run, "--set", "seed=2")
    expect(r.returncode == 2 and run in r.stderr and "weights.qpw" in r.stderr and "--overwrite" in r.stderr,
           "non-empty --out refused with exit 2 naming folder and contents", r)
    with open(os.path.join(run, "weights.qpw"), "rb") as f:
        expect(f.read() == weights, "refused run left the weights alone")

    # --resume with another config: refused (config hash).
    r = qplan(args, "--out", run, "--resume", "--set", "seed=2")
    expect(r.returncode == 2 and "config_hash" in r.stderr, "--resume with another config refused", r)
    # --resume of a complete run: refused.
    r = qplan(args, "--out", run, "--resume")
    expect(r.returncode == 2 and "already complete" in r.stderr, "--resume of a complete run refused", r)

    # --overwrite on a folder qplan did not write: refused, the user's file kept.
    user = os.path.join(args.work, "user")
    os.makedirs(user)
    with open(os.path.join(user, "notes.txt"), "w") as f:
        f.write("mine\n")
    r = qplan(args, "--out", user, "--overwrite")
    expect(r.returncode == 2 and "run.json" in r.stderr and os.path.exists(os.path.join(user, "notes.txt"))
           and len(os.listdir(user)) == 1, "--overwrite without a manifest refused", r)

    # --overwrite on a qplan run: qplan's outputs replaced, a user's file kept.
    with open(os.path.join(run, "notes.txt"), "w") as f:
        f.write("mine\n")
    r = qplan(args, "--out", run, "--overwrite", "--set", "seed=2")
    expect(r.returncode == 0, "--overwrite of a qplan run exits 0", r)
    expect(os.path.exists(os.path.join(run, "notes.txt")), "--overwrite kept the user's file")
    expect(manifest(run)["config_hash"] != m["config_hash"] and manifest(run)["state"] == "complete",
           "--overwrite wrote the new run's manifest")

    # A run that fails (diverges) marks its manifest failed with the exit code.
    failed = os.path.join(args.work, "failed")
    r = qplan(args, "--out", failed, "--set", "environment.reward.r_target=1e300", "--set", "policy.lr=10")
    expect(r.returncode == 6, "diverging run exits 6", r)
    if os.path.exists(os.path.join(failed, "run.json")):
        fm = manifest(failed)
        expect(fm["state"] == "failed" and fm.get("exit_code") == 6 and "non-finite" in fm.get("error", ""),
               "failed run's manifest: state failed, exit_code 6, the error")
    else:
        expect(False, "failed run wrote run.json")

    if FAILURES:
        sys.exit("run_folder_check: FAILED\n- " + "\n- ".join(FAILURES))
    print("run_folder_check: all rules hold")


if __name__ == "__main__":
    main()
