#!/usr/bin/env python3
"""ctest driver for exact resume (docs/reliability.md, "Run folders and exact
resume"): runs `qplan train` (or `qplan curriculum`) once to completion, then
again in the same folder, SIGKILLing it at seeded random moments and resuming
with --resume until it completes. weights.qpw, metrics.csv (minus
wall_seconds) and summary.json (minus wall times) must be byte-identical to
the uninterrupted run's, and at least one kill must have interrupted a run
that then resumed from a checkpoint (else the test checked nothing)."""
import argparse
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time


def env():
    e = dict(os.environ)
    e.pop("QPLAN_PLUGIN_PATH", None)  # only the build tree's plugins
    return e


def command(args, resume):
    cmd = [args.qplan, args.mode, args.config, "--out", args.out, "--quiet"]
    if args.mode == "curriculum":
        cmd.append("--no-report")
    for s in args.set:
        cmd += ["--set", s]
    for stage in args.stage:
        cmd += ["--stage", stage]
    if resume:
        cmd.append("--resume")
    return cmd


def run_to_end(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env())
    if r.returncode != 0:
        sys.exit("resume_check: %s exited %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))


def run_folders(root, mode):
    if mode == "train":
        return [root]
    return sorted(os.path.dirname(p) for p in glob.glob(os.path.join(root, "*", "*", "run.json")))


def normalised(folder):
    """The files that must match, with wall times removed."""
    out = {}
    with open(os.path.join(folder, "weights.qpw"), "rb") as f:
        out["weights.qpw"] = f.read()
    with open(os.path.join(folder, "metrics.csv"), encoding="utf-8") as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    if rows[0][-1] != "wall_seconds":
        sys.exit("resume_check: metrics.csv's last column is not wall_seconds")
    out["metrics.csv"] = "\n".join(",".join(r[:-1]) for r in rows)
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    summary.pop("train_wall_seconds")
    summary["test"].pop("wall_seconds")
    out["summary.json"] = json.dumps(summary, sort_keys=True)
    with open(os.path.join(folder, "run.json"), encoding="utf-8") as f:
        manifest = json.load(f)
    if manifest["state"] != "complete":
        sys.exit("resume_check: %s/run.json is %s, not complete" % (folder, manifest["state"]))
    out["config_hash"] = manifest["config_hash"]
    if os.path.exists(os.path.join(folder, "checkpoint.json")):
        sys.exit("resume_check: %s still holds checkpoint.json after completing" % folder)
    return out


def checkpoint_marks(root, mode):
    """The checkpoint.json contents of the run folders (changes at each checkpoint)."""
    marks = []
    for folder in run_folders(root, mode):
        try:
            with open(os.path.join(folder, "checkpoint.json"), encoding="utf-8") as f:
                marks.append(f.read())
        except OSError:
            pass
    return marks


def state_of(root, mode):
    states = []
    for folder in run_folders(root, mode):
        with open(os.path.join(folder, "run.json"), encoding="utf-8") as f:
            states.append(json.load(f)["state"])
    return states


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--qplan", required=True)
    p.add_argument("--mode", choices=["train", "curriculum"], default="train")
    p.add_argument("--config", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--kills", type=int, default=3)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--stage", action="append", default=[], help="curriculum: only this stage")
    p.add_argument("--expect-clipped", action="store_true",
                   help="the run's summary.json must count clipped readings (their resume is checked)")
    args = p.parse_args()

    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    args.out = os.path.join(args.work, "run")
    reference = os.path.join(args.work, "reference")

    start = time.monotonic()
    run_to_end(command(args, resume=False))
    duration = time.monotonic() - start
    os.rename(args.out, reference)  # the same --out for both runs: paths in summary.json match
    expected = {os.path.relpath(f, reference): normalised(f) for f in run_folders(reference, args.mode)}
    print("uninterrupted run: %.2f s, %d run folder(s)" % (duration, len(expected)))
    if args.expect_clipped:
        for folder in run_folders(reference, args.mode):
            with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
                if not json.load(f)["clipped_readings"]:
                    sys.exit("resume_check: %s/summary.json counts no clipped readings" % folder)

    rng = random.Random(args.seed)
    interrupted = 0
    resumed_from_checkpoint = 0
    for k in range(args.kills):
        cmd = command(args, resume=k > 0)
        before = checkpoint_marks(args.out, args.mode)
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env())
        # Wait for this attempt's first new checkpoint, so that every kill can
        # make progress, then kill after a seeded random extra delay.
        while proc.poll() is None and checkpoint_marks(args.out, args.mode) == before:
            time.sleep(0.005)
        delay = rng.uniform(0.0, 0.3) * duration
        try:
            proc.wait(timeout=delay)
            err = proc.stderr.read().decode()
            if proc.returncode != 0:
                sys.exit("resume_check: %s exited %d\n%s" % (" ".join(cmd), proc.returncode, err))
            print("kill %d: the run completed first" % (k + 1))
            break
        except subprocess.TimeoutExpired:
            had_checkpoint = any(os.path.exists(os.path.join(f, "checkpoint.json"))
                                 for f in run_folders(args.out, args.mode))
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            proc.stderr.close()
            states = state_of(args.out, args.mode)
            print("kill %d, %.2f s after a checkpoint: states %s" % (k + 1, delay, states))
            if "running" in states:
                interrupted += 1
                resumed_from_checkpoint += had_checkpoint
            top_manifest = os.path.join(args.out, "run.json")
            if os.path.exists(top_manifest) and \
                    json.load(open(top_manifest, encoding="utf-8"))["state"] == "complete":
                # The run finished between the timeout and the signal: a
                # further --resume would rightly be refused as complete.
                print("kill %d came after the run completed" % (k + 1))
                break
    top = os.path.join(args.out, "run.json")
    if not (os.path.exists(top) and json.load(open(top, encoding="utf-8"))["state"] == "complete"):
        run_to_end(command(args, resume=True))

    got = {os.path.relpath(f, args.out): normalised(f) for f in run_folders(args.out, args.mode)}
    if sorted(got) != sorted(expected):
        sys.exit("resume_check: run folders differ: %s vs %s" % (sorted(got), sorted(expected)))
    for folder, files in expected.items():
        for name, content in files.items():
            if got[folder][name] != content:
                sys.exit("resume_check: %s/%s differs from the uninterrupted run's" % (folder, name))
    if resumed_from_checkpoint == 0:
        sys.exit("resume_check: no kill interrupted a run that had a checkpoint (%d interrupted); "
                 "the test checked nothing" % interrupted)
    print("resume_check: %d kills interrupted the run (%d with a checkpoint); all outputs "
          "byte-identical to the uninterrupted run" % (interrupted, resumed_from_checkpoint))


if __name__ == "__main__":
    main()
