#!/usr/bin/env python3
"""Keeps the documentation consistent (run by ctest as `docs_links`, label `docs`).

Checks, from the repository root given by --root:
  1. every relative link in README.md and docs/*.md resolves to a file or folder inside the
     repository, and every #anchor to a heading of the target page (GitHub-style slugs, with
     -1, -2, ... for repeated headings);
  2. every reference to a docs page in any tracked file (code comments such as
     "docs/derivatives.md#repeated-singular-values") names an existing page and heading;
  3. every repository path quoted in `backticks` on a docs page exists;
  4. no tracked file refers to material outside the repository (the patterns are assembled at run
     time so that this file does not match them).
Before checking the repository it checks itself on a synthetic tree with known defects: a
checker that accepts a broken link, a bad anchor or a forbidden reference fails the test.

Usage: /usr/bin/python3 tests/docs_links_test.py --root <repository root>
Exit status 0 if everything resolves, 1 otherwise (one line per problem on stderr).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

# Patterns naming material outside the repository. Built from pieces so that this file, which is
# tracked too, does not contain them literally.
FORBIDDEN = [
    ".." + "/shared",
    "/work" + "/shared",
    "NOTES" + ".md",
    "NOTES" + " §",
]

# A reference to a docs page anywhere in the tree: docs/<page>.md with an optional #anchor.
DOCS_REF = re.compile("(?<![A-Za-z0-9_./-])" + "docs" + r"/([A-Za-z0-9_.-]+\.md)(?:#([\w-]+))?")
MD_LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+\"[^\"]*\")?\s*$")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
# Top-level folders whose paths, quoted in backticks on a docs page, must exist.
PATH_ROOTS = ("lib", "solvers", "tests", "experiments", "benchmarks", "docs", "python", "cmake")
REPO_PATH = re.compile(r"^[A-Za-z0-9_.+-]+(?:/[A-Za-z0-9_.+-]+)+/?$")


def slugify(text):
    """GitHub's heading anchor: rendered text, lowercase, punctuation dropped, spaces to '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links and images: their text
    text = text.replace("`", "").replace("*", "")
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def lines_outside_fences(text):
    """(line number, line, stripped line) of the lines outside fenced code blocks (the fences
    themselves excluded)."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if fence:
            if stripped.startswith(fence):
                fence = None
            continue
        if stripped.startswith("```") or stripped.startswith("~~~"):
            fence = stripped[:3]
            continue
        yield number, line, stripped


def markdown_lines(text):
    """(line number, line) outside fenced code blocks and display math; inline math and code
    spans blanked."""
    in_math = False
    for number, line, stripped in lines_outside_fences(text):
        if in_math:
            if "$$" in stripped:
                in_math = False
            continue
        if stripped.startswith("$$") and stripped.count("$$") == 1:
            in_math = True
            continue
        line = re.sub(r"\$\$.*?\$\$", " ", line)
        line = re.sub(r"(?<!\\)\$[^$]+?(?<!\\)\$", " ", line)
        yield number, line


def anchors_of(text):
    """The set of heading anchors of a Markdown page, duplicates numbered as GitHub does."""
    seen = {}
    anchors = set()
    for _, line, _ in lines_outside_fences(text):
        m = HEADING.match(line)
        if not m:
            continue
        slug = slugify(m.group(2))
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        anchors.add(slug if n == 0 else "%s-%d" % (slug, n))
    return anchors


class Checker:
    def __init__(self, root, use_git=True):
        self.root = os.path.realpath(root)
        self.use_git = use_git
        self.problems = []
        self.counts = {"links": 0, "docs_refs": 0, "paths": 0, "files": 0}
        self._anchors = {}

    def problem(self, path, line, message):
        rel = os.path.relpath(path, self.root)
        self.problems.append("%s:%d: %s" % (rel, line, message))

    def read(self, path):
        with open(path, "rb") as f:
            return f.read()

    def anchors(self, path):
        if path not in self._anchors:
            self._anchors[path] = anchors_of(self.read(path).decode("utf-8", "replace"))
        return self._anchors[path]

    def tracked_files(self):
        if self.use_git:
            try:
                out = subprocess.run(["git", "-C", self.root, "ls-files", "-z"], check=True,
                                     capture_output=True).stdout
                files = [f for f in out.decode("utf-8", "replace").split("\0") if f]
                if files:
                    return sorted(files)
            except (OSError, subprocess.CalledProcessError):
                pass
        files = []
        for dirpath, dirnames, filenames in os.walk(self.root):
            dirnames[:] = sorted(d for d in dirnames
                                 if not d.startswith("build") and d not in (".git", "__pycache__"))
            for name in filenames:
                files.append(os.path.relpath(os.path.join(dirpath, name), self.root))
        return sorted(files)

    def docs_pages(self):
        pages = [os.path.join(self.root, "README.md")]
        docs = os.path.join(self.root, "docs")
        if os.path.isdir(docs):
            pages += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
        return [p for p in pages if os.path.isfile(p)]

    def inside(self, path):
        return path == self.root or path.startswith(self.root + os.sep)

    def check_target(self, page, line, target):
        """A relative link target `path#anchor` written on `page`."""
        self.counts["links"] += 1
        path, _, anchor = target.partition("#")
        if path:
            resolved = os.path.realpath(os.path.join(os.path.dirname(page), path))
        else:
            resolved = page
        if not self.inside(resolved):
            self.problem(page, line, "link '%s' leaves the repository" % target)
            return
        if not os.path.exists(resolved):
            self.problem(page, line, "link '%s': no such file" % target)
            return
        if anchor:
            if not resolved.endswith(".md") or not os.path.isfile(resolved):
                self.problem(page, line, "link '%s': anchor on a file that is not Markdown" % target)
            elif anchor not in self.anchors(resolved):
                self.problem(page, line, "link '%s': no heading '#%s' in %s"
                             % (target, anchor, os.path.relpath(resolved, self.root)))

    def check_page(self, page):
        text = self.read(page).decode("utf-8", "replace")
        for number, line in markdown_lines(text):
            paths = [m.group(2) for m in CODE_SPAN.finditer(line)]
            bare = CODE_SPAN.sub(" ", line)
            targets = [m.group(1) for m in MD_LINK.finditer(bare)]
            m = REF_DEF.match(bare)
            if m:
                targets.append(m.group(1))
            for target in targets:
                if SCHEME.match(target) or target.startswith("//"):
                    continue
                self.check_target(page, number, target)
            if os.path.dirname(page) == os.path.join(self.root, "docs"):
                for p in paths:
                    p = p.strip()
                    if REPO_PATH.match(p) and p.split("/")[0] in PATH_ROOTS and "#" not in p:
                        self.counts["paths"] += 1
                        if not os.path.exists(os.path.join(self.root, p)):
                            self.problem(page, number, "path `%s` does not exist" % p)

    def check_tree(self):
        forbidden = [p.encode() for p in FORBIDDEN]
        for rel in self.tracked_files():
            path = os.path.join(self.root, rel)
            if not os.path.isfile(path):
                continue  # tracked but deleted in the work tree
            data = self.read(path)
            self.counts["files"] += 1
            for pattern in forbidden:
                at = data.find(pattern)
                while at >= 0:
                    self.problem(path, data.count(b"\n", 0, at) + 1,
                                 "refers to '%s', which is outside the repository"
                                 % pattern.decode())
                    at = data.find(pattern, at + 1)
            if b"\0" in data[:8192]:
                continue  # binary
            text = data.decode("utf-8", "replace")
            for number, line in enumerate(text.splitlines(), 1):
                for m in DOCS_REF.finditer(line):
                    self.counts["docs_refs"] += 1
                    page = os.path.join(self.root, "docs", m.group(1))
                    if not os.path.isfile(page):
                        self.problem(path, number, "reference to missing page docs/%s"
                                     % m.group(1))
                    elif m.group(2) and m.group(2) not in self.anchors(page):
                        self.problem(path, number, "reference docs/%s#%s: no such heading"
                                     % (m.group(1), m.group(2)))

    def run(self):
        for page in self.docs_pages():
            self.check_page(page)
        self.check_tree()
        return self.problems


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def self_check():
    """The checker must accept a correct synthetic tree and reject each planted defect."""
    failures = []
    expect_slugs = {
        "The paper's approximation": "the-papers-approximation",
        "Eq. 12": "eq-12",
        "`pinv`": "pinv",
        "Chain rule for V1, V2, V4, V6": "chain-rule-for-v1-v2-v4-v6",
        "Wächter and Biegler 2006": "wächter-and-biegler-2006",
        "Bedrossian et al. 1990": "bedrossian-et-al-1990",
        "Full and model variants": "full-and-model-variants",
    }
    for heading, slug in expect_slugs.items():
        if slugify(heading) != slug:
            failures.append("slugify(%r) = %r, expected %r" % (heading, slugify(heading), slug))
    dup = anchors_of("# A\n## Setup\n## Setup\n```\n## Not a heading\n```\n## Setup\n")
    if dup != {"a", "setup", "setup-1", "setup-2"}:
        failures.append("duplicate headings gave %s" % sorted(dup))

    docs_ref = "docs" + "/"
    page_a = docs_ref + "a.md"
    with tempfile.TemporaryDirectory() as root:
        write(root, "README.md",
              "# Top\n\n## Local\n\nSee [good](%sa.md#good), [dup](%sa.md#good-1), [self](#local),\n"
              "[web](https://example.org/x.md#y), and `[not a link](nowhere.md)`.\n\n"
              "```\n[in a fence](fenced-missing.md)\n```\n\n$[math](math-missing.md)$\n"
              "BROKEN_FILE [x](%smissing.md)\nBAD_ANCHOR [y](%sa.md#nope)\n"
              % (docs_ref, docs_ref, docs_ref, docs_ref))
        write(root, page_a,
              "# Page A\n\n## Good\n\n## Good\n\nBack to [top](../README.md#local).\n"
              "Code in `src/x.cpp` exists. MISSING_PATH `lib/none.cpp`.\n"
              "OUTSIDE [out](../../elsewhere.md)\n")
        write(root, "src/x.cpp",
              "// See %sa.md#good-1 (fine).\n// BAD_REF %sa.md#wrong\n// FORBIDDEN %s\n"
              % (docs_ref, docs_ref, FORBIDDEN[2]))
        # Shadow the pattern of the tree walk: a build folder is not part of the tree.
        write(root, "build-x/ignored.md", FORBIDDEN[0] + "\n")
        checker = Checker(root, use_git=False)
        problems = checker.run()
        text = {}
        for rel in ("README.md", page_a, "src/x.cpp"):
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                text[rel] = f.read().splitlines()

        def line_of(rel, marker):
            return next(i for i, l in enumerate(text[rel], 1) if marker in l)

        expected = {
            "README.md:%d" % line_of("README.md", "BROKEN_FILE"): "no such file",
            "README.md:%d" % line_of("README.md", "BAD_ANCHOR"): "no heading '#nope'",
            page_a + ":%d" % line_of(page_a, "MISSING_PATH"): "does not exist",
            page_a + ":%d" % line_of(page_a, "OUTSIDE"): "leaves the repository",
            "src/x.cpp:%d" % line_of("src/x.cpp", "BAD_REF"): "no such heading",
            "src/x.cpp:%d" % line_of("src/x.cpp", "FORBIDDEN"): "outside the repository",
        }
        for where, what in expected.items():
            if not any(p.startswith(where + ":") and what in p for p in problems):
                failures.append("planted defect not reported: %s (%s)" % (where, what))
        for p in problems:
            if not any(p.startswith(where + ":") for where in expected):
                failures.append("false alarm on the synthetic tree: %s" % p)
        if checker.counts["links"] < 6 or checker.counts["docs_refs"] < 2:
            failures.append("too few links checked: %s" % checker.counts)
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."))
    args = parser.parse_args()
    failures = self_check()
    if failures:
        for f in failures:
            print("docs_links_test: self-check: " + f, file=sys.stderr)
        return 1
    checker = Checker(args.root)
    problems = checker.run()
    for p in problems:
        print("docs_links_test: " + p, file=sys.stderr)
    c = checker.counts
    print("docs_links_test: %d links, %d docs references, %d quoted paths, %d files checked; "
          "%d problems" % (c["links"], c["docs_refs"], c["paths"], c["files"], len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
