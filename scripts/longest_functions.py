#!/usr/bin/env python3
"""The longest functions of the C++ under a folder, longest first.

  scripts/longest_functions.py [FOLDER ...] [--top N] [--over LINES]

A function's length is its lines from the first line of its declaration to its closing brace,
lambdas and local classes inside it included (they are part of what a reader reads). Found by
matching braces in the code with comments, strings and preprocessor lines removed: a brace
opens a function body where what comes before it, since the last `;`, `{` or `}`, has a
parameter list and ends with `)`, a qualifier (const, override, noexcept...) or a trailing
return type. Exit 1 with --over when a function is longer than that.
"""
import argparse
import os
import re
import sys

QUALIFIERS = {"const", "override", "final", "noexcept", "mutable", "volatile", "&", "&&"}
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try|return)\b")
TYPE_SCOPE = re.compile(r"^\s*(template\s*<.*>\s*)?(class|struct|union|enum)\b", re.S)


def strip(text):
    """Comments, string and character literals and preprocessor lines blanked, newlines kept."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append("\n")
                    i += 2
                    continue
                i += 1
            continue
        if c == "/" and text.startswith("//", i):
            while i < n and text[i] != "\n":
                i += 1
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
            continue
        if c == "R" and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append('""' + "\n" * text.count("\n", i, end))
                i = end
                continue
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
            continue
        out.append(c)
        line_start = c == "\n" or (line_start and c in " \t")
        i += 1
    return "".join(out)


def is_function_header(header):
    h = header.strip()
    if "(" not in h or CONTROL.match(h) or TYPE_SCOPE.match(h) or h.startswith("namespace"):
        return False
    if re.search(r"->\s*[\w:<>,\s*&]+$", h):
        return True
    last = re.split(r"\s+", h)[-1] if h else ""
    return h.endswith(")") or last in QUALIFIERS or re.search(r"\)\s*(const|noexcept|override|final|&|&&|\s)*$", h) is not None


def functions(path):
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # (kind, name, start line)
    header, header_line = "", None
    line = 1
    for c in text:
        if c == "\n":
            line += 1
            header += " "
            continue
        in_function = any(k == "function" for k, _, _ in stack)
        if c == "{":
            if in_function:
                stack.append(("block", "", line))
            elif is_function_header(header):
                name = re.search(r"([~\w:]+|operator\s*\S+)\s*\(", header)
                stack.append(("function", name.group(1) if name else "?", header_line or line))
                header, header_line = "", None
            elif TYPE_SCOPE.match(header) or header.strip().startswith(("namespace", "extern")) or not header.strip():
                stack.append(("scope", "", line))
                header, header_line = "", None
            else:
                stack.append(("initializer", "", line))  # a brace initializer: the header goes on
            continue
        if c == "}":
            if stack:
                kind, name, start = stack.pop()
                if kind == "function":
                    yield name, start, line
                if kind != "initializer" and not in_function:
                    header, header_line = "", None
            continue
        if in_function:
            continue
        if c == ";":
            if not stack or stack[-1][0] != "initializer":
                header, header_line = "", None
            continue
        if header_line is None and not c.isspace():
            header_line = line
        header += c


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="*", default=["src/tangle"])
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--over", type=int, help="exit 1 if a function is longer than this")
    args = parser.parse_args()
    found = []
    for folder in args.folders:
        for root, _, files in os.walk(folder):
            for f in sorted(files):
                if f.endswith((".cpp", ".h", ".hpp", ".cc")):
                    path = os.path.join(root, f)
                    for name, start, end in functions(path):
                        found.append((end - start + 1, path, start, name))
    found.sort(key=lambda x: (-x[0], x[1], x[2]))
    for length, path, start, name in found[: args.top]:
        print(f"{length:5d}  {path}:{start}  {name}")
    over = [x for x in found if args.over is not None and x[0] > args.over]
    print(f"{len(found)} functions; {sum(1 for x in found if x[0] > 100)} over 100 lines, {sum(1 for x in found if x[0] > 60)} over 60")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
