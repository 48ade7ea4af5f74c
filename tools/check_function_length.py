#!/usr/bin/env python3
"""Size limits of the sources (run by ctest as `function_length`, label `docs`).

Fails, naming each offender, when
  1. a C++ function (free function, member function, constructor, operator; defined at namespace
     or class scope) is longer than --max-function-lines (default 80): its length is counted in
     physical lines from the first line of its declaration (a `template <...>` line included) to
     its closing brace, comments and blank lines included; a lambda or local class counts as part
     of the function it is written in;
  2. a source file (C++ or Python) is longer than --max-file-lines (default 400).
Scanned: the C++ (.cpp .cc .hpp .h) and Python (.py) files under lib/, solvers/, experiments/,
python/src/ and benchmarks/ of the repository given by --root.

The C++ scan is lexical, not a parser: comments, string and character literals (raw strings
included) and preprocessor lines are blanked first, so braces inside them do not count; then every
`{` at namespace or class scope is classified by the text before it (namespace, class/struct/union/
enum, initializer, or a function when a parameter list closes the text, followed only by
qualifiers or a constructor's initializer list).

Known offenders listed in tools/function_length_exceptions.txt (`PATH FUNCTION` per line) are
printed but do not fail; an entry that is no longer over the limit fails, so the list only shrinks.

Before scanning the repository it checks itself on synthetic sources with known lengths (tricky
braces in literals, comments, initializer lists, lambdas, in-class definitions, an 80-line and an
81-line function, a 401-line file): a checker that misses a long function or flags a short one
fails the run, and so does one that excuses an unlisted offender or keeps a stale entry.

Usage: /usr/bin/python3 tools/check_function_length.py --root <repository root>
Exit status 0 if every function and file is within the limits or listed, 1 otherwise (one line per
offender on stderr: `path:line: function NAME is N lines (limit 80)`, `path: file is N lines
(limit 400)`).
"""
import argparse
import os
import re
import sys
import tempfile

SCAN_DIRS = ["lib", "solvers", "experiments", "python/src", "benchmarks"]
CXX_EXT = (".cpp", ".cc", ".hpp", ".h")
PY_EXT = (".py",)
SKIP_DIRS = {".git", "__pycache__"}
# Known offenders, tolerated until they are split (path relative to --root).
EXCEPTIONS = "tools/function_length_exceptions.txt"


def blank_literals(text):
    """Returns text with comments, string/char literals and preprocessor lines replaced by spaces
    (newlines kept, so offsets and line numbers are unchanged). A string literal keeps its quotes
    so that `extern "C"` stays recognisable."""
    out = list(text)
    i, n = 0, len(text)
    line_start = True  # only whitespace since the last newline

    def blank(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if c == "\n":
            line_start = True
            i += 1
            continue
        if line_start and c == "#":  # preprocessor line, with backslash continuations
            j = i
            while j < n and text[j] != "\n":
                if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n":
                    j += 2
                    continue
                if text.startswith("/*", j):  # a block comment may span lines
                    e = text.find("*/", j + 2)
                    j = n if e < 0 else e + 2
                    continue
                j += 1
            blank(i, j)
            i = j
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
            continue
        m = re.match(r'(?:u8|u|U|L)?R"([^()\\\s]{0,16})\(', text[i:i + 40])
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = text.find(")" + m.group(1) + '"', i + m.end())
            j = n if end < 0 else end + len(m.group(1)) + 2
            blank(i + 1, j - 1)
            i = j
            continue
        if c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            # A ' after a digit or letter is a digit separator (1'000) or part of a u8'x' prefix
            # handled by the quote itself; character literals follow an operator or space.
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            blank(i + 1, min(j, n))
            i = j + 1
            continue
        i += 1
    return "".join(out)


TEMPLATE_HEAD = re.compile(r"\btemplate\s*<")
QUALIFIERS = re.compile(
    r"^(?:\s*(?:const|volatile|noexcept|override|final|mutable|constexpr|&&|&|"
    r"->[^;{}=]*|requires\b[^;{}]*|try))*\s*$")
CONTROL = re.compile(r"\b(?:if|for|while|switch|catch|do|else|return)\s*$")


def strip_templates(header):
    """Removes `template <...>` heads (balanced angle brackets)."""
    while True:
        m = TEMPLATE_HEAD.search(header)
        if not m:
            return header
        depth, j = 1, m.end()
        while j < len(header) and depth:
            depth += {"<": 1, ">": -1}.get(header[j], 0)
            j += 1
        header = header[:m.start()] + " " + header[j:]


def matching_open(s, close):
    """Index of the '(' that matches the ')' at s[close], or -1."""
    depth = 0
    for k in range(close, -1, -1):
        if s[k] == ")":
            depth += 1
        elif s[k] == "(":
            depth -= 1
            if depth == 0:
                return k
    return -1


def top_level(s):
    """s with everything inside (), [] and <> of a template argument list replaced by spaces."""
    out, depth = [], 0
    for ch in s:
        if ch in "([":
            depth += 1
            out.append(ch)
        elif ch in ")]":
            depth = max(0, depth - 1)
            out.append(ch)
        else:
            out.append(" " if depth else ch)
    return "".join(out)


def classify(header):
    """What a '{' opens at namespace or class scope, from the text before it:
    ('namespace'|'class'|'other'|'ctor_init', None) or ('function', name)."""
    h = re.sub(r"\boperator\s*(?:\(\s*\)|\[\s*\]|[^\s(]+)", "operator_", header)
    h = strip_templates(h).strip()
    if re.search(r"\bnamespace\b", h) or re.fullmatch(r'extern\s*"\s*"', h):
        return "namespace", None
    if re.search(r"\benum\b", h):
        return "other", None
    top = top_level(h)
    if "=" in top.replace("==", "").replace("!=", "").replace("<=", "").replace(">=", ""):
        return "other", None
    close = h.rfind(")")
    if close >= 0:
        rest = h[close + 1:]
        opening = matching_open(h, close)
        # Constructor initializer list: `Foo(args) : a_(x), b_{y}` -- the first ')' at top level
        # followed by ':' closes the parameter list.
        params_close = close
        m = re.search(r"\)\s*(?:noexcept\s*)?:(?!:)", top)
        if m:
            params_close = m.start()
            opening = matching_open(h, params_close)
            rest = ""
        if opening >= 0 and QUALIFIERS.match(rest):
            before = h[:opening].rstrip()
            if CONTROL.search(before) or not before:
                return "other", None
            ident = re.search(r"[A-Za-z_~][\w:~]*$", before)
            if ident and not re.search(r"[\]}]\s*$", before):
                return "function", ident.group(0).replace("operator_", "operator")
    if re.search(r"\b(?:class|struct|union)\b", top):
        return "class", None
    if re.search(r"\)\s*(?:noexcept\s*)?:(?!:)", top):
        return "ctor_init", None
    return "other", None


def line_of(offsets, pos):
    """1-based line number of character position pos (offsets: start of each line)."""
    lo, hi = 0, len(offsets) - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if offsets[mid] <= pos:
            lo = mid
        else:
            hi = mid - 1
    return lo + 1


def cxx_functions(text):
    """[(name, first_line, lines)] of every function defined at namespace or class scope."""
    code = blank_literals(text)
    offsets = [0] + [m.end() for m in re.finditer("\n", code)]
    stack = []  # scope kinds: 'namespace', 'class', 'function', 'other'
    header_start = 0  # start of the text that precedes the next '{' at this scope
    funcs = []
    open_func = None  # (name, header position) of the function being read
    i, n = 0, len(code)
    while i < n:
        c = code[i]
        in_body = any(k in ("function", "other") for k in stack)
        if c == "{":
            if in_body:
                stack.append("other")  # a block, lambda or initializer inside a body
            else:
                header = code[header_start:i]
                kind, name = classify(header)
                if header.count("(") > header.count(")") or kind == "ctor_init" or (
                        kind == "function" and re.search(r"[\w>]\s*$", header)
                        and re.search(r"\)\s*:(?!:)", top_level(header))
                        and not re.search(r"\)\s*$", header)):
                    # Braces inside an open parenthesis (`a_({1, 2})`) or a brace-initialised
                    # member of a constructor's initializer list (`b_{y}`): not a body.
                    depth, j = 1, i + 1
                    while j < n and depth:
                        depth += {"{": 1, "}": -1}.get(code[j], 0)
                        j += 1
                    i = j
                    continue
                if kind == "function":
                    start = header_start + len(header) - len(header.lstrip())
                    open_func = (name, start)
                    stack.append("function")
                elif kind in ("namespace", "class"):
                    stack.append(kind)
                else:
                    stack.append("other")
                header_start = i + 1
        elif c == "}":
            kind = stack.pop() if stack else "namespace"
            if kind == "function" and open_func:
                first = line_of(offsets, open_func[1])
                last = line_of(offsets, i)
                funcs.append((open_func[0], first, last - first + 1))
                open_func = None
            if not any(k in ("function", "other") for k in stack):
                header_start = i + 1
        elif c == ";" and not in_body:
            header_start = i + 1
        elif c == ":" and not in_body and re.search(r"\b(?:public|private|protected)\s*$",
                                                       code[header_start:i]):
            header_start = i + 1
        i += 1
    return funcs


def scan_file(path, rel, max_function, max_file):
    """Offenders of one file: (rel, key, report line); key is the function's name, or None for
    the file itself."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    problems = []
    lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
    if lines > max_file:
        problems.append((rel, None, f"{rel}: file is {lines} lines (limit {max_file})"))
    if rel.endswith(CXX_EXT):
        for name, first, length in cxx_functions(text):
            if length > max_function:
                problems.append((rel, name, f"{rel}:{first}: function {name} is {length} lines "
                                            f"(limit {max_function})"))
    return problems


def scan_tree(root, max_function, max_file, dirs=SCAN_DIRS):
    problems = []
    for d in dirs:
        top = os.path.join(root, d)
        for dirpath, dirnames, filenames in os.walk(top):
            dirnames[:] = sorted(x for x in dirnames
                                 if x not in SKIP_DIRS and not x.startswith("build"))
            for fn in sorted(filenames):
                if fn.endswith(CXX_EXT + PY_EXT):
                    path = os.path.join(dirpath, fn)
                    problems += scan_file(path, os.path.relpath(path, root), max_function,
                                          max_file)
    return problems


def read_exceptions(path):
    """{(path, function name or None)} from an exceptions file: one `PATH FUNCTION` (or `PATH`
    alone for a whole file) per line, '#' starts a comment."""
    out = set()
    if not os.path.exists(path):
        return out
    with open(path, encoding="utf-8") as f:
        for line in f:
            words = line.split("#", 1)[0].split()
            if words:
                out.add((words[0], words[1] if len(words) > 1 else None))
    return out


def judge(problems, exceptions):
    """(failures, excused): offenders not listed, plus a failure for every listed entry that is
    no longer over the limit (the list may only shrink); listed offenders are excused."""
    keys = {(rel, name) for rel, name, _ in problems}
    failures = [line for rel, name, line in problems if (rel, name) not in exceptions]
    excused = [line for rel, name, line in problems if (rel, name) in exceptions]
    for rel, name in sorted(exceptions - keys, key=str):
        what = f"function {name}" if name else "the file"
        failures.append(f"{rel}: {what} is listed in {EXCEPTIONS} but within the limits (or "
                        f"gone): remove the entry")
    return failures, excused


def body(k):
    return "".join(f"  x += {i};\n" for i in range(k))


def self_test():
    """Runs the checker on synthetic sources with known answers; returns a list of failures."""
    # Each case: source text and the expected (name, first_line, lines) of every function.
    f80 = "int Eighty(int x) {\n" + body(78) + "}\n"  # 80 lines
    f81 = "int EightyOne(int x) {\n" + body(79) + "}\n"  # 81 lines
    tricky = (
        "// a comment with a brace {\n"                                     # 1
        "#define OPEN {\n"                                                  # 2
        "namespace a {\n"                                                   # 3
        "namespace {\n"                                                     # 4
        "const char* kText = \"}}}{\";\n"                                   # 5
        "const char kBrace = '{';\n"                                        # 6
        "const std::vector<int> kList = {1, 2, {3}};\n"                     # 7
        "enum class E { kA, kB };\n"                                        # 8
        "}  // namespace\n"                                                 # 9
        "template <typename T, int N = 3>\n"                                # 10
        "T Twice(const T& t) noexcept {\n"                                  # 11
        "  auto f = [&](int k) { return t * k; };  /* } */\n"               # 12
        "  const std::string raw = R\"x(}})\" )x\";\n"                      # 13
        "  if (t > 0) {\n"                                                  # 14
        "    return f(2);\n"                                                # 15
        "  }\n"                                                             # 16
        "  return t;\n"                                                     # 17
        "}\n"                                                               # 18
        "class Box : public Base {\n"                                       # 19
        " public:\n"                                                        # 20
        "  Box(int w, int h) : w_{w}, h_(h), v_{{1, 2}} {\n"                # 21
        "    w_ += 1;\n"                                                    # 22
        "  }\n"                                                             # 23
        "  bool operator()(int k) const { return k > 0; }\n"                # 24
        "  int Area() const;\n"                                             # 25
        "  struct Inner {\n"                                                # 26
        "    int Get() const { return 1; }\n"                               # 27
        "  };\n"                                                            # 28
        " private:\n"                                                       # 29
        "  int w_ = 0, h_{0};\n"                                            # 30
        "};\n"                                                              # 31
        "int Box::Area() const {\n"                                         # 32
        "  return w_ * h_;\n"                                               # 33
        "}\n"                                                               # 34
        "auto Box2::Make() -> std::unique_ptr<Box> {\n"                     # 35
        "  return nullptr;\n"                                               # 36
        "}\n"                                                               # 37
        "extern \"C\" {\n"                                                  # 38
        "int CFunc(void) { return 0; }\n"                                   # 39
        "}\n"                                                               # 40
        "Box::Box(int w)\n"                                                 # 41
        "    : v_({1, 2}),\n"                                               # 42
        "      w_{w} {\n"                                                   # 43
        "  h_ = 2;\n"                                                       # 44
        "}\n"                                                               # 45
        "}  // namespace a\n")                                              # 46
    expected_tricky = [("Twice", 10, 9), ("Box", 21, 3), ("operator", 24, 1), ("Get", 27, 1),
                       ("Box::Area", 32, 3), ("Box2::Make", 35, 3), ("CFunc", 39, 1),
                       ("Box::Box", 41, 5)]
    failures = []
    got = cxx_functions(tricky)
    if got != expected_tricky:
        failures.append(f"tricky source: got {got}, expected {expected_tricky}")
    got = cxx_functions("namespace x {\n" + f80 + f81 + "}\n")
    if got != [("Eighty", 2, 80), ("EightyOne", 82, 81)]:
        failures.append(f"80/81-line functions: got {got}")
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "lib", "src"))
        os.makedirs(os.path.join(tmp, "experiments", "plots"))
        with open(os.path.join(tmp, "lib", "src", "long.cpp"), "w") as f:
            f.write(f80 + f81)
        with open(os.path.join(tmp, "lib", "src", "ok.hpp"), "w") as f:
            f.write("\n" * 400)
        with open(os.path.join(tmp, "experiments", "plots", "big.py"), "w") as f:
            f.write("x = 1\n" * 401)
        problems = scan_tree(tmp, 80, 400)
        long_cpp = os.path.join("lib", "src", "long.cpp")
        big_py = os.path.join("experiments", "plots", "big.py")
        want = [long_cpp + ":81: function EightyOne is 81 lines (limit 80)",
                big_py + ": file is 401 lines (limit 400)"]
        got = judge(problems, set())[0]
        if got != want:
            failures.append(f"synthetic tree: got {got}, expected {want}")
        # A listed offender is excused; a listed entry that is within the limits fails.
        got = judge(problems, {(long_cpp, "EightyOne"), (long_cpp, "Eighty")})
        want = ([big_py + ": file is 401 lines (limit 400)",
                 f"{long_cpp}: function Eighty is listed in {EXCEPTIONS} but within the limits "
                 "(or gone): remove the entry"],
                [long_cpp + ":81: function EightyOne is 81 lines (limit 80)"])
        if got != want:
            failures.append(f"exceptions: got {got}, expected {want}")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", required=True, help="repository root")
    ap.add_argument("--max-function-lines", type=int, default=80)
    ap.add_argument("--max-file-lines", type=int, default=400)
    ap.add_argument("--list", action="store_true",
                    help="print every function with its length (longest first) and exit 0")
    args = ap.parse_args()
    failures = self_test()
    if failures:
        for f in failures:
            print(f"check_function_length: self-test failed: {f}", file=sys.stderr)
        return 1
    if args.list:
        rows = []
        for d in SCAN_DIRS:
            for dirpath, dirnames, filenames in os.walk(os.path.join(args.root, d)):
                dirnames[:] = [x for x in dirnames
                               if x not in SKIP_DIRS and not x.startswith("build")]
                for fn in filenames:
                    if fn.endswith(CXX_EXT):
                        p = os.path.join(dirpath, fn)
                        with open(p, encoding="utf-8", errors="replace") as f:
                            for name, first, length in cxx_functions(f.read()):
                                rows.append((length, f"{os.path.relpath(p, args.root)}:{first}",
                                             name))
        for length, where, name in sorted(rows, reverse=True):
            print(f"{length:5d} {where} {name}")
        return 0
    problems = scan_tree(args.root, args.max_function_lines, args.max_file_lines)
    failures, excused = judge(problems,
                              read_exceptions(os.path.join(args.root, EXCEPTIONS)))
    for line in excused:
        print(f"{line} [listed in {EXCEPTIONS}]")
    for line in failures:
        print(line, file=sys.stderr)
    if failures:
        print(f"check_function_length: {len(failures)} problems", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
