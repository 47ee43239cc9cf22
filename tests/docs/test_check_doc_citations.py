"""scripts/check_doc_citations.py on scratch trees: what it accepts and what it refuses."""

import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "check_doc_citations.py")

DOC = textwrap.dedent("""\
    # Guide

    ## Install layout

    Text.

    **Seeding.** A paragraph with a bold lead.

    ## 11. A numbered heading: with `code` (and more)
    """)


class CheckDocCitations(unittest.TestCase):
    def tree(self, files):
        root = tempfile.mkdtemp(prefix="qplan-citations-")
        self.addCleanup(shutil.rmtree, root, True)
        files = dict(files)
        files.setdefault("docs/guide.md", DOC)
        files.setdefault("README.md", "# qplan\n")
        for path, text in files.items():
            full = os.path.join(root, path)
            os.makedirs(os.path.dirname(full), exist_ok=True)
            with open(full, "w", encoding="utf-8") as f:
                f.write(text)
        return root

    def run_on(self, root):
        return subprocess.run([sys.executable, SCRIPT, root], capture_output=True, text=True)

    def test_cited_sections_that_exist_pass(self):
        root = self.tree({
            "core/include/a.hpp": textwrap.dedent("""\
                #pragma once
                // Where it is installed: docs/guide.md, "Install layout"; why it
                // is seeded first: docs/guide.md ("Seeding"), and
                // docs/guide.md, "A numbered heading: with
                // code".
                """),
            "plugins/p/README.md": "See [the guide](../../docs/guide.md), \"install layout\".\n",
            "tests/unit/test_a.cpp": "// issue #13 may be named in a test\n",
            "docs/history.md": "# History\n\nIssue #12 changed it.\n",
        })
        result = self.run_on(root)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertEqual(result.stdout, "")

    def test_a_missing_section_is_named_with_file_and_line(self):
        root = self.tree({"libs/b.hpp": "#pragma once\n\n// docs/guide.md, \"Bench memory\".\n"})
        result = self.run_on(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn('libs/b.hpp:3: cites docs/guide.md, "Bench memory", which has no such section',
                      result.stdout)

    def test_a_section_wrapped_over_comment_lines_is_checked_whole(self):
        root = self.tree({"runtime/c.hpp": "// docs/guide.md, \"Install\n// nowhere\".\n"})
        result = self.run_on(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn('runtime/c.hpp:1: cites docs/guide.md, "Install nowhere"', result.stdout)

    def test_a_missing_docs_file_is_named(self):
        root = self.tree({"apps/d.cpp": "// docs/nothere.md, \"Install layout\"\n"})
        result = self.run_on(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn("apps/d.cpp:1: cites docs/nothere.md, which does not exist", result.stdout)

    def test_issue_numbers_in_production_sources_are_refused(self):
        root = self.tree({
            "ompl_bridge/e.hpp": "#pragma once\n// PolicyPlanner (issue #4 §3): a planner.\n",
            "configs/f.yaml": "# a sweep (#13): jobs\nseed: 0\n",
            "CMakeLists.txt": "# Issue #11: plan\n",
        })
        result = self.run_on(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn("ompl_bridge/e.hpp:2: names an issue ('issue #4')", result.stdout)
        self.assertIn("configs/f.yaml:1: names an issue ('#13)')", result.stdout)
        self.assertIn("CMakeLists.txt:1: names an issue ('Issue #11')", result.stdout)

    def test_a_docs_citation_in_the_docs_is_checked_too(self):
        root = self.tree({"docs/other.md": "# Other\n\nAs docs/guide.md, \"Nowhere\" says.\n"})
        result = self.run_on(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn('docs/other.md:3: cites docs/guide.md, "Nowhere"', result.stdout)


if __name__ == "__main__":
    unittest.main()
