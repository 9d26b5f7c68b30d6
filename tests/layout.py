#!/usr/bin/env python3
"""Checks that README.md's Layout table matches the tree: each row for a
folder under src/ or include/ names every file directly in that folder,
and every file name the row gives exists there.

usage: python3 tests/layout.py [README.md]
"""

import os
import re
import sys


def rows(readme):
    text = open(readme, encoding="utf-8").read()
    table = text.split("## Layout", 1)[1]
    for line in table.splitlines():
        m = re.match(r"^\| `([^`]+)/` \| (.*) \|$", line)
        if m:
            yield m.group(1), m.group(2)


def main():
    readme = sys.argv[1] if len(sys.argv) > 1 else "README.md"
    root = os.path.dirname(os.path.abspath(readme))
    problems = []
    checked = 0
    for folder, what in rows(readme):
        if not folder.startswith(("src", "include")):
            continue
        path = os.path.join(root, folder)
        if not os.path.isdir(path):
            problems.append("%s/: no such folder" % folder)
            continue
        named = set(re.findall(r"`([A-Za-z0-9_.]+\.[a-z]+)`", what))
        present = {f for f in os.listdir(path)
                   if os.path.isfile(os.path.join(path, f))}
        for f in sorted(present - named):
            problems.append("%s/%s: in the tree, not in README's Layout" %
                            (folder, f))
        for f in sorted(named - present):
            # A row may name the public headers it implements.
            if not any(os.path.isfile(os.path.join(root, d, f))
                       for d in ("include/quatrot",)):
                problems.append("%s/%s: in README's Layout, not in the tree"
                                % (folder, f))
        checked += 1
    for folder in ("src", "include/quatrot"):
        for d, subdirs, _ in os.walk(os.path.join(root, folder)):
            rel = os.path.relpath(d, root)
            if not any(rel == f for f, _ in rows(readme)):
                problems.append("%s/: a folder README's Layout has no row for"
                                % rel)
    for p in problems:
        print("layout: " + p)
    print("layout: %d folders checked, %d problems" % (checked, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
