#!/usr/bin/env python3
"""The size rules of STYLE.md for the libraries: no source file over 900 lines, no function
over 120 lines (data tables excepted). Prints each breach as file:line and exits 1 when any."""
import re
import sys
from pathlib import Path

MAX_FILE = 900
MAX_FUNCTION = 120
LIBRARIES = ["libcore", "sim", "scale", "injury", "render"]
# Data tables: one statement that lists rows, not logic.
EXEMPT = {"libcore/src/schema_table.cc"}

SIGNATURE = re.compile(r"^( *)(?:template <[^>]*> *)?[A-Za-z_][\w:<>,*& ]*[\s*&]~?[A-Za-z_][\w:]*\(")
CONTROL = re.compile(r"^\s*(if|for|while|switch|return|else|do|case|catch)\b")


def functions(lines):
    """(first line, length, name) of each function definition: a signature at some indent whose
    body closes with a '}' at the same indent."""
    i = 0
    while i < len(lines):
        m = SIGNATURE.match(lines[i])
        if not m or CONTROL.match(lines[i]) or lines[i].rstrip().endswith(";"):
            i += 1
            continue
        indent = m.group(1)
        j = i
        while j < len(lines) and j < i + 8 and not lines[j].rstrip().endswith("{"):
            if lines[j].rstrip().endswith((";", "}")):
                break
            j += 1
        if j >= len(lines) or not lines[j].rstrip().endswith("{"):
            i += 1
            continue
        close = indent + "}"
        k = j + 1
        while k < len(lines) and not (lines[k].startswith(close) and not lines[k].startswith(close + " else")):
            k += 1
        if k < len(lines):
            name = re.search(r"([~\w:]+)\(", lines[i]).group(1)
            yield i + 1, k - i + 1, name
            i = j + 1  # nested definitions (lambdas, local classes) are counted too
        else:
            i += 1


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent
    breaches = []
    for lib in LIBRARIES:
        for path in sorted((root / lib).rglob("*")):
            if path.suffix not in (".cc", ".h") or not path.is_file():
                continue
            rel = path.relative_to(root).as_posix()
            if rel in EXEMPT:
                continue
            lines = path.read_text(encoding="utf-8").split("\n")
            if len(lines) - 1 > MAX_FILE:
                breaches.append(f"{rel}:1: file has {len(lines) - 1} lines (at most {MAX_FILE})")
            for line, length, name in functions(lines):
                if length > MAX_FUNCTION:
                    breaches.append(f"{rel}:{line}: function {name} has {length} lines (at most {MAX_FUNCTION})")
    for b in breaches:
        print(b)
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
