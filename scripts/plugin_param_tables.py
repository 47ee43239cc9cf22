#!/usr/bin/env python3
"""Regenerates the key tables in the docs from `qplan plugins --params`.

A generated table sits between two marker lines in a Markdown file:

    <!-- qplan plugins --params double_bp_q -->
    | key | type | default | range | meaning |
    |---|---|---|---|---|
    ...
    <!-- end of generated table -->

The first marker holds the arguments of the command (a name, and `--set
key=value` for required keys; paths relative to the repository root). The
key, type, default and range columns come from the command; the meaning
column is written by hand and kept by key when the table is regenerated (a
new key gets an empty one). docs/plugins.md, "Every key of a plugin".

    python3 scripts/plugin_param_tables.py --qplan build/release/bin/qplan          # rewrite
    python3 scripts/plugin_param_tables.py --qplan build/release/bin/qplan --check  # ctest

--check changes nothing and exits 1, with a diff, when a committed table
differs from what the command prints. Standard library only.
"""

import argparse
import difflib
import json
import pathlib
import re
import shlex
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parent.parent
BEGIN = re.compile(r"^<!-- qplan plugins --params (?P<args>.+?) -->$")
END = "<!-- end of generated table -->"
HEADER = ["key", "type", "default", "range", "meaning"]
# Where tables may live: plugin READMEs and the docs.
DEFAULT_FILES = ["plugins/*/README.md", "docs/*.md"]


def listing(qplan, args):
    """The --json listing of `qplan plugins --params ARGS`, run in the repo root."""
    command = [qplan, "plugins", "--params"] + args + ["--json"]
    run = subprocess.run(command, cwd=REPO, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit("%s failed (exit %d):\n%s" % (shlex.join(command), run.returncode,
                                                      run.stderr.strip()))
    return json.loads(run.stdout)


def cells(line):
    """The cells of a Markdown table row (a `\\|` inside a cell is no border)."""
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]


def code(text):
    return "`%s`" % text


def render(data, old_rows):
    """The table of `data`, with the meanings of `old_rows` (the block's old lines) kept by key."""
    meanings = {}
    for line in old_rows:
        if line.startswith("|") and not line.startswith("|---"):
            row = cells(line)
            if len(row) == len(HEADER) and row[0] != "key":
                meanings[row[0]] = row[-1]
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for k in data["keys"]:
        key = code(k["key"])
        default = "required" if k["required"] else k["default"]
        if not k["required"] and not default.startswith("("):
            default = code(default)
        row = [key, k["type"], default, k["range"], meanings.get(key, "")]
        lines.append("| " + " | ".join(row) + " |")
    if data.get("stopped"):
        lines.append("")
        lines.append("Configuring stops at a required key: %s" % data["stopped"])
    return lines


def regenerate(path, qplan):
    """The file's text with every generated table rewritten."""
    lines = path.read_text().split("\n")
    out = []
    i = 0
    while i < len(lines):
        match = BEGIN.match(lines[i])
        out.append(lines[i])
        i += 1
        if not match:
            continue
        end = i
        while end < len(lines) and lines[end] != END:
            end += 1
        if end == len(lines):
            raise SystemExit("%s: the table after '%s' has no '%s' line"
                             % (path, lines[i - 1], END))
        out.extend(render(listing(qplan, shlex.split(match.group("args"))), lines[i:end]))
        out.append(END)
        i = end + 1
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--qplan", required=True, help="the qplan binary")
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 when a table differs")
    parser.add_argument("files", nargs="*", help="Markdown files (default: %s)"
                        % " ".join(DEFAULT_FILES))
    args = parser.parse_args()
    qplan = str(pathlib.Path(args.qplan).resolve())
    files = [pathlib.Path(f).resolve() for f in args.files] or sorted(
        p for pattern in DEFAULT_FILES for p in REPO.glob(pattern))
    stale = []
    tables = 0
    holding = 0
    for path in files:
        text = path.read_text()
        count = sum(1 for line in text.split("\n") if BEGIN.match(line))
        if count == 0:
            continue
        tables += count
        holding += 1
        new = regenerate(path, qplan)
        if new == text:
            continue
        if args.check:
            stale.append(path)
            sys.stdout.writelines(difflib.unified_diff(
                text.splitlines(True), new.splitlines(True),
                "%s (committed)" % path.relative_to(REPO),
                "%s (qplan plugins --params)" % path.relative_to(REPO)))
        else:
            path.write_text(new)
            print("rewrote %s" % path.relative_to(REPO))
    if stale:
        print("\n%d file(s) hold key tables that differ from `qplan plugins --params`. "
              "Regenerate them with\n  python3 scripts/plugin_param_tables.py --qplan %s\n"
              "(it keeps the meaning column) and commit the result."
              % (len(stale), args.qplan))
        return 1
    if args.check:
        print("%d generated key table(s) in %d file(s), as qplan prints them" % (tables, holding))
    return 0


if __name__ == "__main__":
    sys.exit(main())
