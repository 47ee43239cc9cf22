#!/usr/bin/python3
"""Checks that the sources cite docs sections, not issues, and that every cited section exists.

The rule of docs/architecture.md, "Where things are explained":

1. No production source names an issue by its number (the word "issue" and
   a number sign, or a bare parenthesised number sign): production sources
   are everything under the folders below but their test/ and tests/ folders;
   docs/ and tests/ may name issues.
2. A citation of a docs section (a docs/ or README path, a comma, the section
   in double quotes; a parenthesis before the quote and a Markdown link to
   the file are allowed) names a file that exists and a section it has: a
   heading or a paragraph's bold lead whose text starts with the cited text
   (backticks, a leading "11. " and case are ignored). Checked in production
   sources and in README.md and docs/.

Usage: check_doc_citations.py [SOURCE_DIR]   (default: this script's tree).
Exit 0 when both hold, 1 with one line per finding (file:line: what) when not.
Standard library only.
"""

import bisect
import os
import re
import sys

PRODUCTION_ROOTS = ["core", "libs", "runtime", "bench", "ompl_bridge", "plugins", "apps",
                    "cmake", "scripts", "examples", "perf", "fuzz", "configs"]
PRODUCTION_FILES = ["CMakeLists.txt", "CMakePresets.json"]
SKIPPED_DIRS = {"test", "tests", "build", "__pycache__", ".git"}
TEXT_SUFFIXES = (".hpp", ".cpp", ".h", ".c", ".cmake", ".txt", ".in", ".py", ".sh", ".yaml",
                 ".yml", ".md", ".json", ".supp")

ISSUE_REF = re.compile(r"\bissues? #\d+|(?<![\w&#/])#\d{1,3}(?:'s|\)|,| §)", re.IGNORECASE)
CITATION = re.compile(
    r"(?:\[[^\]\n]*\]\((?P<link>[^)\s]+?\.md)(?:#[^)\s]*)?\)"
    r"|(?P<path>(?:\.\./)*(?:[\w-]+/)*(?:docs/(?:[\w-]+/)*[\w.-]+|README)\.md))"
    r"(?:,[ ]?|[ ])\(?\"(?P<section>[\w`][^\"]{1,99})\"")
HEADING = re.compile(r"^(?:#{1,6}[ \t]+(?P<heading>.+?)[ \t]*#*|\*\*(?P<bold>[^*]+?)\*\*.*)$",
                     re.MULTILINE)


def normalise(text):
    text = text.replace("`", "").replace("\\", "").strip()
    text = re.sub(r"^\d+\.\s+", "", text)
    return " ".join(text.split()).lower()


def text_files(root):
    for name in PRODUCTION_FILES:
        path = os.path.join(root, name)
        if os.path.isfile(path):
            yield path
    for top in PRODUCTION_ROOTS:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("."))
            for name in sorted(files):
                if name.endswith(TEXT_SUFFIXES):
                    yield os.path.join(folder, name)


def doc_files(root):
    yield os.path.join(root, "README.md")
    for folder, dirs, files in os.walk(os.path.join(root, "docs")):
        dirs.sort()
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(folder, name)


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


class Sections:
    def __init__(self):
        self.cache = {}

    def of(self, path):
        if path not in self.cache:
            found = []
            for m in HEADING.finditer(read(path)):
                found.append(normalise(m.group("heading") or m.group("bold")))
            self.cache[path] = found
        return self.cache[path]


COMMENT_MARKER = re.compile(r"^[ \t]*(?:///?|#+(?![\w#])|\*(?!\*))?[ \t]*")


def flatten(text):
    """The text as one line, each line's comment marker dropped, and where each line starts."""
    parts, starts, at = [], [], 0
    for number, line in enumerate(text.split("\n"), 1):
        piece = COMMENT_MARKER.sub("", line, count=1) if number > 1 else line
        starts.append(at)
        parts.append(piece)
        at += len(piece) + 1
    return " ".join(parts), starts


def check_citations(root, path, text, sections, findings):
    flat, starts = flatten(text)
    for m in CITATION.finditer(flat):
        cited = m.group("link") or m.group("path")
        candidates = [os.path.normpath(os.path.join(os.path.dirname(path), cited)),
                      os.path.normpath(os.path.join(root, cited))]
        if "/" not in cited:
            candidates.append(os.path.join(root, "docs", cited))
        target = next((c for c in candidates if os.path.isfile(c)), None)
        where = "%s:%d" % (os.path.relpath(path, root), bisect.bisect_right(starts, m.start()))
        if target is None:
            findings.append("%s: cites %s, which does not exist" % (where, cited))
            continue
        want = normalise(m.group("section"))
        if not any(h.startswith(want) for h in sections.of(target)):
            findings.append("%s: cites %s, \"%s\", which has no such section" %
                            (where, os.path.relpath(target, root), m.group("section")))


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    findings = []
    sections = Sections()
    for path in text_files(root):
        text = read(path)
        for number, line in enumerate(text.splitlines(), 1):
            if re.match(r"\s*#\s*(include|define|if|ifdef|ifndef|endif|else|elif|pragma|undef|error)\b",
                        line):
                continue
            m = ISSUE_REF.search(line)
            if m:
                findings.append("%s:%d: names an issue (%r): cite the docs section that explains it"
                                % (os.path.relpath(path, root), number, m.group(0)))
        check_citations(root, path, text, sections, findings)
    for path in doc_files(root):
        if os.path.isfile(path):
            check_citations(root, path, read(path), sections, findings)
    for finding in findings:
        print(finding)
    if findings:
        print("%d finding(s)" % len(findings), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
