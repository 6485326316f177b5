#!/usr/bin/env python3
"""The house's rules (docs/architecture.md), checked on the source tree.

1. Layers: dem/ includes nothing of ours above it and no deal.II; fem/ stands beside dem/ and
   includes neither dem/ nor coupling/; coupling/ includes neither studies/ nor apps/;
   studies/ does not include apps/.
2. apps/ holds the command-line programs only: under 30 % of the code's lines (C++ and Python
   in dem/, fem/, coupling/, studies/, apps/), and every command file under 250 lines.
3. No function (C++ or Python) over 100 lines, in the libraries, the programs, the tests, the
   scripts and the examples.

Exit 0 when every rule holds; otherwise one line per breach on stderr, and exit 1.
"""
import os
import re
import sys

CODE = ("dem", "fem", "coupling", "studies", "apps")
FUNCTION_HOMES = CODE + ("tests", "scripts", "examples", "docs")
FORBIDDEN = {
    "dem": ("fem/", "coupling/", "studies/", "apps/", "deal.II/"),
    "fem": ("dem/", "coupling/", "studies/", "apps/"),
    "coupling": ("studies/", "apps/"),
    "studies": ("apps/",),
}
APPS_SHARE = 0.30
COMMAND_LINES = 250
FUNCTION_LINES = 100
NOT_A_FUNCTION = ("if", "for", "while", "switch", "catch", "do", "else", "try", "namespace",
                  "class", "struct", "enum", "union", "extern", "return")


def sources(root, folder, endings):
    for base, dirs, files in os.walk(os.path.join(root, folder)):
        dirs[:] = [d for d in dirs if not d.startswith(".") and d != "build"]
        for f in sorted(files):
            if f.endswith(endings):
                yield os.path.join(base, f)


def lines_of(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read().split("\n")


def layer_breaches(root):
    include = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
    for layer, banned in FORBIDDEN.items():
        for path in sources(root, layer, (".h", ".cc")):
            for n, line in enumerate(lines_of(path), 1):
                m = include.match(line)
                if m and m.group(1).startswith(banned):
                    yield "%s:%d: %s/ includes %s" % (path, n, layer, m.group(1))


def code_lines(root, folder):
    return sum(len(lines_of(p)) - 1 for p in sources(root, folder, (".h", ".cc", ".py")))


def size_breaches(root):
    total = sum(code_lines(root, f) for f in CODE)
    apps = code_lines(root, "apps")
    if total and apps / total >= APPS_SHARE:
        yield "apps/ holds %d of %d code lines (%.1f %%; allowed: under %d %%)" % (
            apps, total, 100 * apps / total, 100 * APPS_SHARE)
    for path in sources(root, "apps", (".cc",)):
        n = len(lines_of(path)) - 1
        if n >= COMMAND_LINES:
            yield "%s: %d lines (allowed: under %d for a command file)" % (path, n, COMMAND_LINES)


def without_literals(text):
    """C++ text with comments, strings and characters blanked (newlines kept)."""
    out, k, n = [], 0, len(text)
    while k < n:
        c = text[k]
        if text.startswith("//", k):
            while k < n and text[k] != "\n":
                k += 1
        elif text.startswith("/*", k):
            end = text.find("*/", k + 2)
            end = n if end < 0 else end + 2
            out.append("\n" * text.count("\n", k, end))
            k = end
        elif text.startswith('R"', k):
            m = re.match(r'R"([^(\s]*)\(', text[k:])
            end = text.find(")" + m.group(1) + '"', k) if m else -1
            end = n if end < 0 else end + len(m.group(1)) + 2
            out.append("\n" * text.count("\n", k, end))
            k = end
        elif c in "\"'":
            j = k + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" ")
            k = j + 1
        else:
            out.append(c)
            k += 1
    return "".join(out)


def cpp_functions(path):
    """(name line, first line, last line) of every function body at namespace or class scope."""
    text = without_literals("\n".join(lines_of(path)))
    # Preprocessor lines (with their continuations) are not statements.
    text = re.sub(r"(?m)^[ \t]*#(?:.*\\\n)*.*$", "", text)
    scopes = []  # for each open brace: whether it opens a function body
    statement, line, start, began = "", 1, 1, 1
    for c in text:
        if c == "\n":
            line += 1
        if c == "{":
            head = re.sub(r"\s+", " ", statement).strip()
            inside = any(scopes)
            first = re.match(r"[A-Za-z_]\w*", head.lstrip(":~ "))
            is_function = (not inside and "(" in head and not head.endswith("=") and
                           not (first and first.group(0) in NOT_A_FUNCTION) and
                           not re.search(r"=\s*\[", head))
            scopes.append(is_function)
            if is_function:
                start = began
            statement = ""
        elif c == "}":
            if scopes and scopes.pop() and not any(scopes):
                yield start, line
            statement = ""
        elif c == ";":
            statement = ""
        else:
            if not statement.strip():
                statement, began = "", line
            statement += c


def python_functions(path):
    lines = lines_of(path)
    for k, line in enumerate(lines):
        m = re.match(r"(\s*)(async\s+)?def\s", line)
        if not m:
            continue
        indent, last = len(m.group(1)), k
        for j in range(k + 1, len(lines)):
            body = lines[j]
            if body.strip() and len(body) - len(body.lstrip()) <= indent:
                break
            if body.strip():
                last = j
        yield k + 1, last + 1


def function_breaches(root):
    for folder in FUNCTION_HOMES:
        for path in sources(root, folder, (".h", ".cc", ".py")):
            spans = python_functions(path) if path.endswith(".py") else cpp_functions(path)
            for first, last in spans:
                if last - first + 1 > FUNCTION_LINES:
                    yield "%s:%d: a function of %d lines (allowed: %d at most)" % (
                        path, first, last - first + 1, FUNCTION_LINES)


def main(root):
    breaches = list(layer_breaches(root)) + list(size_breaches(root)) + list(function_breaches(root))
    for b in breaches:
        print("house rule: " + os.path.relpath(b, root) if b.startswith(root) else "house rule: " + b,
              file=sys.stderr)
    print("house rules: %d breach(es)" % len(breaches))
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main(os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")))
