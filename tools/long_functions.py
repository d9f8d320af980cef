#!/usr/bin/env python3
"""Functions and lambdas longer than a limit, and .cc files longer than another (issue #20: no
function over about 80 lines without a reason, no .cc over about 600 lines).

  tools/long_functions.py [--limit 80] [--file-limit 600] [PATH ...]   (default: src bench tools)

Brace counting, not a compiler: comments, string and character literals and preprocessor lines
are blanked, then a '{' at namespace or class scope whose header (the text since the last ';',
'{' or '}' there) has a parameter list opens a function, and a '{' inside a function after a
lambda introducer opens a lambda. A function's length counts the lines from its signature's
first line to its closing brace. Good enough for this code base's formatting (clang-format);
a macro that opens or closes braces would confuse it.
"""
import argparse
import os
import re


def blank(text):
    """The text with everything but newlines replaced by spaces."""
    return re.sub(r"[^\n]", " ", text)


def strip(src):
    """Source with comments and literals blanked (line numbers kept)."""
    out, i, n = [], 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(src[i:j]))
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(blank(src[i:j]))
        elif src.startswith('R"', i) and not (i > 0 and (src[i - 1].isalnum() or src[i - 1] == "_")):
            delimiter = re.match(r'R"([^(]*)\(', src[i:]).group(1)
            j = src.find(")" + delimiter + '"', i) + len(delimiter) + 2
            out.append('""' + blank(src[i + 2:j]))
        elif c == '"' or (c == "'" and not (i > 0 and src[i - 1].isalnum())):  # not 1'000
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == "\\" else 1
            j += 1
            out.append(c + blank(src[i + 1:j - 1]) + c)
        else:
            j = i + 1
            out.append(c)
        i = j
    text = "".join(out)
    # Preprocessor lines, with their continuations.
    return re.sub(r"(?m)^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", lambda m: blank(m.group(0)), text)


CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else|try)\b\s*(\(.*\))?\s*$", re.S)
LAMBDA = re.compile(r"\]\s*(\((?:[^()]|\([^()]*\))*\))?\s*(mutable|constexpr|noexcept)?\s*"
                    r"(->\s*[\w:<>,\s\*&]+)?\s*$", re.S)
FUNCTION_NAME = re.compile(r"([~\w:]+)\s*(?:<[^<>]*>)?\s*\($")


def scan(path):
    """(length, kind, name, first line) of every function and lambda, and the file's lines."""
    with open(path, encoding="utf-8", errors="replace") as f:
        raw = f.read()
    src = strip(raw)
    line_of, line = [], 1
    for ch in src:
        line_of.append(line)
        line += ch == "\n"
    stack, found, header_start = [], [], 0  # stack: (kind, name, first line)
    for i, ch in enumerate(src):
        at_scope = not stack or stack[-1][0] in ("namespace", "class")
        if ch == ";" and at_scope:
            header_start = i + 1
        elif ch == "{":
            header = src[header_start:i]
            h = header.strip()
            first = line_of[header_start + len(header) - len(header.lstrip())] if h else line_of[i]
            in_function = any(kind in ("function", "lambda") for kind, _, _ in stack)
            kind, name = "other", ""
            if re.match(r"(inline\s+)?namespace\b", h) or h.startswith('extern ""'):
                kind = "namespace"
            elif not in_function and re.search(r"\b(class|struct|union|enum)\b", h) and \
                    "(" not in h.split("=")[0]:
                kind = "class"
            elif not in_function and "(" in h and not h.endswith("="):
                kind = "function"
                if re.match(r"TEST(_F|_P)?\(", h):
                    name = re.sub(r"\s+", "", h[:h.find(")") + 1])
                else:
                    m = FUNCTION_NAME.search(h[:h.find("(") + 1])
                    name = m.group(1) if m else (h.split("(")[0].split() or ["?"])[-1]
            elif in_function and LAMBDA.search(h[-400:]) and not CONTROL.search(h[-200:]):
                kind = "lambda"
                name = "lambda in " + next(n for k, n, _ in reversed(stack) if k == "function")
            stack.append((kind, name, first))
            header_start = i + 1
        elif ch == "}":
            if stack:
                kind, name, first = stack.pop()
                if kind in ("function", "lambda"):
                    found.append((line_of[i] - first + 1, kind, name, first))
            if not stack or stack[-1][0] in ("namespace", "class"):
                header_start = i + 1
    return found, raw.count("\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="*", default=["src", "bench", "tools"])
    parser.add_argument("--limit", type=int, default=80, help="longest function, in lines")
    parser.add_argument("--file-limit", type=int, default=600, help="longest .cc, in lines")
    args = parser.parse_args()
    long_functions, long_files = [], []
    for root in args.paths:
        paths = [root] if os.path.isfile(root) else sorted(
            os.path.join(d, f) for d, _, files in os.walk(root) for f in files)
        for path in paths:
            if not path.endswith((".cc", ".h", ".cpp", ".hpp")):
                continue
            found, lines = scan(path)
            if path.endswith(".cc") and lines > args.file_limit:
                long_files.append((lines, path))
            long_functions += [(n, kind, name, f"{path}:{first}")
                               for n, kind, name, first in found if n > args.limit]
    print(f"== functions and lambdas over {args.limit} lines ==")
    for n, kind, name, where in sorted(long_functions, reverse=True):
        print(f"{n:5d}  {kind:8s}  {name}  {where}")
    print(f"== .cc files over {args.file_limit} lines ==")
    for n, path in sorted(long_files, reverse=True):
        print(f"{n:5d}  {path}")


if __name__ == "__main__":
    main()
