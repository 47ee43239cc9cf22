#!/usr/bin/env python3
"""Runs a command and checks its exit code and its stdout (one regex, matched
against some line), so that a checker that crashes (Python exits 1 on an
uncaught exception too) cannot pass for one that rejects its input.

usage: expect_run.py --exit N [--stdout REGEX] -- command args...
"""
import argparse
import re
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--exit", type=int, required=True, dest="exit_code")
    parser.add_argument("--stdout", default=None, help="regex one stdout line must match")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no command")
    result = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(result.stdout)
    sys.stderr.write(result.stderr)
    ok = True
    if result.returncode != args.exit_code:
        print("expect_run: exit code %d, expected %d" % (result.returncode, args.exit_code))
        ok = False
    if "Traceback (most recent call last)" in result.stderr:
        print("expect_run: the command crashed")
        ok = False
    if args.stdout is not None:
        pattern = re.compile(args.stdout)
        if not any(pattern.search(line) for line in result.stdout.splitlines()):
            print("expect_run: no stdout line matches %r" % args.stdout)
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
