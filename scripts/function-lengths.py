#!/usr/bin/env python3
"""Lists C++ functions longer than a limit (#15: none over 80 lines in pipeline/,
converters/, cli/). A function is a definition starting at namespace level (indent 0 or
inside a class, indent 2) whose signature has parentheses and whose body opens with "{";
its length counts the lines from the signature's first line to the closing brace.

  scripts/function-lengths.py [--limit 80] DIR...
"""
import argparse
import pathlib
import re

KEYWORDS = re.compile(r"^\s*(namespace|struct|class|enum|union|if|for|while|switch|extern)\b")


def functions(path):
    lines = path.read_text(errors="replace").splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        indent = len(line) - len(line.lstrip())
        starts = (indent in (0, 2) and line.strip() and not line.lstrip().startswith(("//", "#", "}"))
                  and not KEYWORDS.match(line) and not line.rstrip().endswith(";"))
        if not starts:
            i += 1
            continue
        # The signature runs until a line ending in "{" (or a ";": a declaration).
        j = i
        while j < len(lines) and not lines[j].rstrip().endswith("{") and not lines[j].rstrip().endswith(";"):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";") or "(" not in " ".join(lines[i:j + 1]) \
                or "=" in lines[i].split("(")[0]:
            i = j + 1
            continue
        depth, k = 0, j
        while k < len(lines):
            code = re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'|//.*', "", lines[k])
            depth += code.count("{") - code.count("}")
            if depth <= 0:
                break
            k += 1
        name = re.sub(r"\s+", " ", " ".join(l.strip() for l in lines[i:j + 1]))[:90]
        yield i + 1, k - i + 1, name
        i = k + 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    over = []
    for d in a.dirs:
        for p in sorted(pathlib.Path(d).rglob("*")):
            if p.suffix in (".cpp", ".h") and p.is_file():
                over += [(n, f"{p}:{line}", name) for line, n, name in functions(p) if n > a.limit]
    for n, where, name in sorted(over, reverse=True):
        print(f"{n:4d} lines  {where}  {name}")
    print(f"{len(over)} function(s) over {a.limit} lines")
    return 1 if over else 0


if __name__ == "__main__":
    raise SystemExit(main())
