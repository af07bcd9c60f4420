#!/usr/bin/env python3
"""The compiled mode of vkc's own builds (VKC_COMPILED): a generated copy of the headers whose non-template inline
functions are declarations only, plus the translation units that define them once.

vkc is header-only, and its headers stay so: users include include/vkc and nothing here concerns them. A header-only
library's cost is that every translation unit that includes it parses and semantically checks every inline
function body and compiles every function it calls. For the project's own tests and tutorials (twenty translation
units, each including most of the library) that is most of the build. This script writes, from include/vkc:

  OUT/include/vkc/**.hpp   every header, with each namespace-scope `inline` function that is not a template (a line
                           starting with `inline`, its name unqualified, its return type not deduced) turned into
                              <signature without inline>
                              #if defined(VKC_COMPILED_GROUP) && VKC_COMPILED_GROUP == k
                              { body }
                              #else
                              ;
                              #endif
                           and `#line` directives that keep diagnostics pointing at the original header;
  OUT/src/vkc_compiled_k.cpp  k = 1..G: defines VKC_COMPILED_GROUP k and includes the headers of group k, so each
                           function is defined in exactly one of them (headers are spread over the G groups by the
                           size of their function bodies, so that the G translation units compile in parallel).

Templates, class member functions and constexpr functions keep their bodies (they must be visible where used).
Files are only rewritten when their content changes, so a header edit recompiles only what includes it.

Usage: vkc_split_headers.py SOURCE_INCLUDE_DIR OUT_DIR GROUPS [--list]
  --list prints the generated files (one per line) without writing anything, for CMake's OUTPUT list.
"""
import pathlib
import re
import sys

INLINE_START = re.compile(r"^inline\s", re.M)


def skip_literal(s, i):
    """If s[i] starts a comment, string or character literal, return the index after it; else return i."""
    if s.startswith("//", i):
        j = s.find("\n", i)
        return len(s) if j < 0 else j
    if s.startswith("/*", i):
        j = s.find("*/", i + 2)
        return len(s) if j < 0 else j + 2
    if s[i] in "\"'":
        q = s[i]
        j = i + 1
        while j < len(s) and s[j] != q:
            j += 2 if s[j] == "\\" else 1
        return j + 1
    return i


def match(s, i, open_ch, close_ch):
    """s[i] == open_ch: the index of its matching close_ch (comments and literals skipped)."""
    depth = 0
    while i < len(s):
        j = skip_literal(s, i)
        if j != i:
            i = j
            continue
        c = s[i]
        if c == open_ch:
            depth += 1
        elif c == close_ch:
            depth -= 1
            if depth == 0:
                return i
        i += 1
    raise ValueError("unbalanced " + open_ch)


def find_code(s, i, chars):
    """The first index >= i of one of `chars` outside comments and literals."""
    while i < len(s):
        j = skip_literal(s, i)
        if j != i:
            i = j
            continue
        if s[i] in chars:
            return i
        i += 1
    return -1


def functions(s):
    """(start, name, body_open, body_close) of every strippable definition; (start, name, None, None) of every
    `inline` declaration without a body."""
    out = []
    pos = 0
    while True:
        m = INLINE_START.search(s, pos)
        if not m:
            return out
        start = m.start()
        pos = m.end()
        line_before = s[:start].rstrip("\n").rsplit("\n", 1)[-1].strip()
        if line_before.startswith("template"):
            continue
        paren = find_code(s, start, "(;{=")
        if paren < 0 or s[paren] != "(":
            continue  # a variable or something else
        head = s[start:paren]
        if re.search(r"\b(auto|constexpr|operator)\b", head) or "::" in head.split()[-1]:
            continue
        name = re.search(r"(\w+)\s*$", head)
        if not name:
            continue
        close = match(s, paren, "(", ")")
        body = find_code(s, close + 1, "{;")
        if body < 0 or s[body] == ";":
            out.append((start, name.group(1), None, None))  # a declaration
            continue
        end = match(s, body, "{", "}")
        out.append((start, name.group(1), body, end))
        pos = end + 1


def transform(s, path, group, stripped_names):
    """The header with its function bodies guarded by group `group`; `#line` keeps the original line numbers."""
    out = ['#line 1 "%s"\n' % path]
    last = 0
    for start, name, body, end in functions(s):
        if body is None and name not in stripped_names:
            continue
        out.append(s[last:start])
        if body is None:  # a forward declaration of a stripped function: no longer inline
            last = start + len("inline") + 1
            continue
        out.append(s[start + len("inline") + 1:body].rstrip() + "\n")
        line_body = s.count("\n", 0, body) + 1
        out.append("#if defined(VKC_COMPILED_GROUP) && VKC_COMPILED_GROUP == %d\n" % group)
        out.append('#line %d "%s"\n' % (line_body, path))
        out.append(" " * (body - s.rfind("\n", 0, body) - 1) + s[body:end + 1])
        out.append("\n#else\n;\n#endif\n")
        # the rest of the original line after the body's closing brace (if any), then the lines after it
        last = end + 1
        line_after = s.count("\n", 0, end) + 1
        if s.startswith("\n", last):
            last += 1
            line_after += 1
        out.append('#line %d "%s"\n' % (line_after, path))
    out.append(s[last:])
    return "".join(out)


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    src = pathlib.Path(argv[1]).resolve()
    out = pathlib.Path(argv[2])
    groups = int(argv[3])
    list_only = "--list" in argv[4:]
    if groups < 1:
        sys.exit("vkc_split_headers.py: GROUPS must be >= 1, got %d" % groups)
    headers = sorted(p for p in (src / "vkc").rglob("*.hpp"))
    rel = [p.relative_to(src).as_posix() for p in headers]
    sources = ["src/vkc_compiled_%d.cpp" % k for k in range(1, groups + 1)]
    if list_only:
        for r in rel:
            print((out / "include" / r).as_posix())
        for r in sources:
            print((out / r).as_posix())
        return
    texts = {r: p.read_text() for r, p in zip(rel, headers)}
    found = {r: functions(t) for r, t in texts.items()}
    stripped = {name for f in found.values() for _, name, body, _ in f if body is not None}
    # groups: greedy by body size, largest first
    size = {r: sum(e - b for _, _, b, e in f if b is not None) for r, f in found.items()}
    load = [0] * groups
    members = [[] for _ in range(groups)]
    group_of = {}
    for r in sorted(rel, key=lambda r: -size[r]):
        if size[r] == 0:
            continue
        k = min(range(groups), key=lambda k: load[k])
        load[k] += size[r]
        members[k].append(r)
        group_of[r] = k + 1

    def write(path, text):
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.read_text() != text:
            path.write_text(text)

    for r, p in zip(rel, headers):
        write(out / "include" / r, transform(texts[r], p.as_posix(), group_of.get(r, 0), stripped))
    for k in range(groups):
        lines = ["// generated by cmake/vkc_split_headers.py: the definitions of the compiled mode, group %d\n" % (k + 1),
                 "#define VKC_COMPILED_GROUP %d\n" % (k + 1)]
        lines += ['#include "%s"\n' % r for r in sorted(members[k])]
        write(out / sources[k], "".join(lines))


if __name__ == "__main__":
    main(sys.argv)
