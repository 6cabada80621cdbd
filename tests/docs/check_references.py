#!/usr/bin/env python3
"""Every reference to the project's documentation resolves inside the repository.

    check_references.py [REPO]

Fails (exit 1, one line per problem: file:line: what) when a tracked file
  * points outside the repository for a design note (the input notes the work
    started from are not part of the project);
  * cites a docs/... path that does not exist;
  * cites a section of a design note ("ch3.md §5.2", "docs/design/ch5.md §1.3, §6.1")
    that has no numbered heading in that chapter's note under docs/design/;
  * cites a label (FLAW-n, INTERP-x) that the cited note, or any note under
    docs/design/ when none is cited on the line, does not define;
and when a relative link of a Markdown file (target or #anchor) does not resolve.
Exit 0 and a one-line summary otherwise.
"""
import os
import re
import subprocess
import sys

# Spelled in pieces so that this file does not match itself.
FORBIDDEN = ["shared" + "/design", ".." + "/shared", "/work" + "/shared"]
TEXT_SUFFIXES = (".h", ".cc", ".c", ".hpp", ".cpp", ".py", ".md", ".txt", ".yaml", ".yml", ".idl", ".sh", ".cmake",
                 ".json", ".cfg", ".toml", ".in")
DOCS_PATH = re.compile(r"(?<![\w./-])docs/[\w./-]*\w")
NOTE_CITE = re.compile(r"(?<![\w-])(?:docs/design/)?(ch\d+)\.md")
SECTION_RUN = re.compile(r"^(?:[\s,/;:()\-–]*(?:and\s+|or\s+)?§\d+(?:\.\d+)*(?:\s+(?:step\s+)?V\b)?)+")
SECTION = re.compile(r"§(\d+(?:\.\d+)*)")
LABEL = re.compile(r"\b(FLAW-\d+(?:\.\.\d+)?|INTERP-[A-Z0-9]+)\b")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
NUMBERED = re.compile(r"^(\d+(?:\.\d+)*)\.?\s")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
ANCHOR_ID = re.compile(r"<a\s+(?:id|name)=\"([^\"]+)\"")


def tracked_files(repo):
    try:
        out = subprocess.run(["git", "-C", repo, "ls-files", "-z"], capture_output=True, check=True).stdout
        return [p for p in out.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []  # not a git checkout (an exported tree): every file but build outputs
        for root, dirs, names in os.walk(repo):
            dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(root, n), repo) for n in names]
        return files


def is_text(path):
    name = os.path.basename(path)
    return path.endswith(TEXT_SUFFIXES) or name in ("CMakeLists.txt", "README", "Dockerfile") or "." not in name


def read_lines(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read().split("\n")
    except (UnicodeDecodeError, OSError):
        return None


def slug(text):
    """GitHub's heading anchor: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`|\*|_(?=\s)|<[^>]+>", "", text.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


class Note:
    """Numbered sections, anchors and labels of one Markdown file."""

    def __init__(self, lines):
        self.sections, self.anchors, self.text = set(), set(), "\n".join(lines)
        fence = False
        for line in lines:
            if line.startswith("```"):
                fence = not fence
            if fence:
                continue
            m = HEADING.match(line)
            if m:
                title = m.group(2)
                self.anchors.add(slug(title))
                n = NUMBERED.match(title)
                if n:
                    self.sections.add(n.group(1))
            self.anchors.update(ANCHOR_ID.findall(line))

    def defines(self, label):
        return re.search(r"(?<![\w-])" + re.escape(label) + r"(?![\w-])", self.text) is not None


def expand(label):
    m = re.match(r"FLAW-(\d+)\.\.(\d+)$", label)
    return ["FLAW-%d" % k for k in range(int(m.group(1)), int(m.group(2)) + 1)] if m else [label]


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    files = [p for p in tracked_files(repo) if is_text(p) and os.path.isfile(os.path.join(repo, p))]
    notes = {}
    for p in files:
        m = re.match(r"docs/design/(ch\d+)\.md$", p)
        if m:
            notes[m.group(1)] = Note(read_lines(os.path.join(repo, p)) or [])
    problems, checked = [], 0

    for p in files:
        lines = read_lines(os.path.join(repo, p))
        if lines is None:
            continue
        for number, line in enumerate(lines, 1):
            where = "%s:%d" % (p, number)
            for bad in FORBIDDEN:
                if bad in line:
                    problems.append("%s: points outside the repository (%r); cite docs/... instead" % (where, bad))
            for m in DOCS_PATH.finditer(line):
                checked += 1
                if not os.path.exists(os.path.join(repo, m.group(0))):
                    problems.append("%s: %s does not exist" % (where, m.group(0)))
            cited = []
            for m in NOTE_CITE.finditer(line):
                chapter = m.group(1)
                cited.append(chapter)
                run = SECTION_RUN.match(line[m.end():])
                if not run:
                    continue
                for section in SECTION.findall(run.group(0)):
                    checked += 1
                    if chapter not in notes:
                        problems.append("%s: cites %s.md §%s, but docs/design/%s.md does not exist" % (where, chapter, section, chapter))
                    elif section not in notes[chapter].sections:
                        problems.append("%s: %s.md has no section §%s" % (where, chapter, section))
            for m in LABEL.finditer(line):
                for label in expand(m.group(1)):
                    checked += 1
                    where_defined = [notes[c] for c in sorted(set(cited)) if c in notes] or list(notes.values())
                    if not any(n.defines(label) for n in where_defined):
                        problems.append("%s: label %s is not defined in %s" % (
                            where, label, ", ".join("docs/design/%s.md" % c for c in sorted(set(cited))) or "docs/design/"))
        if p.endswith(".md"):
            base = os.path.dirname(p)
            fence = False
            for number, line in enumerate(lines, 1):
                if line.startswith("```"):
                    fence = not fence
                if fence:
                    continue
                for target in LINK.findall(line):
                    if re.match(r"[a-z]+:", target):
                        continue  # http(s), mailto
                    checked += 1
                    path, _, anchor = target.partition("#")
                    full = os.path.normpath(os.path.join(repo, base, path)) if path else os.path.join(repo, p)
                    if not full.startswith(repo) or not os.path.exists(full):
                        problems.append("%s:%d: link %s does not resolve" % (p, number, target))
                        continue
                    if anchor and full.endswith(".md"):
                        note = Note(read_lines(full) or [])
                        if anchor not in note.anchors:
                            problems.append("%s:%d: link %s: no heading or anchor '%s' in %s" % (
                                p, number, target, anchor, os.path.relpath(full, repo)))

    for problem in problems:
        print(problem)
    if problems:
        print("check_references: %d problem(s)" % len(problems))
        return 1
    print("check_references: %d references in %d files resolve" % (checked, len(files)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
