#!/usr/bin/env python3
"""List the C++ function definitions longer than a limit (default 120 lines).

Usage: python3 scripts/long-functions.py [--max N] [--all] [PATH ...]
       (default paths: libacslam/src apps; run from the repository root)

A heuristic, not a parser: comments, strings, character literals and preprocessor lines are
blanked, then braces are matched. A `{` outside any function body opens a function when the text
before it (back to the previous `;`, `{` or `}`) has a parenthesised parameter list and is not a
namespace, class, enum, control statement or initialiser. A definition's length runs from the
line of its name to the line of its closing brace, both included. Lambdas and local classes count
as part of their function. Functions named `declarations` (the option tables) are exempt.
Prints `path:line: name N lines` per long function, longest first; exits 1 when it lists any.
"""
import argparse
import os
import re
import sys

EXEMPT = {"declarations"}
CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "try"}


def blank(text):
    """Comments, string and char literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and text[i + 1 : i + 2].isalnum():
                out.append(" ")  # digit separator 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else " " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    # Preprocessor lines (with their continuations) blanked too.
    directive = r"(?m)^[ \t]*#(?:[^\n]*\\\n)*[^\n]*"
    return re.sub(directive, lambda m: re.sub(r"[^\n]", " ", m.group(0)), "".join(out))


def strip_templates(header):
    """`template <...>` prefixes removed."""
    while True:
        m = re.search(r"\btemplate\s*<", header)
        if not m:
            return header
        depth, j = 1, m.end()
        while j < len(header) and depth:
            depth += {"<": 1, ">": -1}.get(header[j], 0)
            j += 1
        header = header[: m.start()] + " " * (j - m.start()) + header[j:]


def function_name(header):
    """The function's name if `header` (text before a `{`) opens a function definition."""
    h = strip_templates(header)
    if re.match(r"\s*(namespace|class|struct|union|enum|extern)\b", h):
        return None
    if re.search(r"(=|\breturn|,)\s*$", h) or not h.strip():
        return None
    # First `(` outside parentheses and template arguments: the parameter list follows the name.
    ops = r"\boperator\s*(<<=?|>>=?|<=>|<=|>=|<|>|->\*?|\(\s*\))"
    h = re.sub(ops, lambda m: "operator" + "@" * (len(m.group(0)) - 8), h)
    depth = angle = 0
    for j, c in enumerate(h):
        if c == "<":
            angle += 1
        elif c == ">" and h[j - 1 : j] != "-" and angle > 0:
            angle -= 1
        if c == "(" and depth == 0 and angle == 0:
            before = h[:j].rstrip()
            name_re = r"((?:[A-Za-z_~][\w]*\s*::\s*)*(?:operator\s*[@\S]+|~?[A-Za-z_]\w*))$"
            m = re.search(name_re, before)
            if not m:
                return None
            name = re.sub(r"\s+", "", m.group(1))
            if name.split("::")[-1] in CONTROL or "]" in before[-2:]:
                return None
            if not re.search(r"\)", h[j:]):
                return None
            return name, m.start(1)
        depth += {"(": 1, ")": -1, "<": 0}.get(c, 0)
    return None


def functions(path):
    """(name, first line, last line) of each function definition in `path`."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = blank(f.read())
    found = []
    stack = []  # one entry per open brace: "fn", "block" or "scope"
    start = 0  # where the text before the next brace starts
    line_at = lambda pos: text.count("\n", 0, pos) + 1
    fn_open = None
    for i, c in enumerate(text):
        if c == ";" and "fn" not in stack:
            start = i + 1
        elif c == "{":
            if "fn" in stack:
                stack.append("block")
            else:
                header = text[start:i]
                got = function_name(header)
                if got:
                    stack.append("fn")
                    fn_open = (got[0], line_at(start + got[1]))
                else:
                    stack.append("scope")
            start = i + 1
        elif c == "}":
            kind = stack.pop() if stack else "scope"
            if kind == "fn":
                found.append((fn_open[0], fn_open[1], line_at(i)))
            start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["libacslam/src", "apps"])
    ap.add_argument("--max", type=int, default=120, help="longest allowed, in lines")
    ap.add_argument("--all", action="store_true", help="list every function with its length")
    a = ap.parse_args()
    files = []
    for p in a.paths:
        if os.path.isfile(p):
            files.append(p)
        for root, _, names in os.walk(p):
            files += [os.path.join(root, n) for n in names if n.endswith((".cpp", ".h", ".hpp"))]
    rows = []
    for path in sorted(files):
        for name, first, last in functions(path):
            n = last - first + 1
            if a.all or (n > a.max and name.split("::")[-1] not in EXEMPT):
                rows.append((n, path, first, name))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    for n, path, first, name in rows:
        print(f"{path}:{first}: {name} {n} lines")
    if not a.all:
        print(f"long-functions: {len(rows)} function(s) over {a.max} lines", file=sys.stderr)
    return 1 if rows and not a.all else 0


if __name__ == "__main__":
    sys.exit(main())
