"""Where each key of a TOML file is written: tomllib gives values, not line numbers, and a bad
study must be reported at its line.

Handles what a study file uses: `[table.sub."quoted"]` headers, `key = value` and
`a.b = value` lines, inline tables (`x = {dist = "uniform", low = 1}`, whose keys get the line
of the `x` key), multi-line arrays (their continuation lines hold no key) and comments.
"""

import re

_BARE = re.compile(r"[A-Za-z0-9_-]+")


def _dotted_key(text, i):
    """Parses a dotted key starting at text[i]; returns (parts, index after the key)."""
    parts = []
    while True:
        while i < len(text) and text[i] in " \t":
            i += 1
        if i < len(text) and text[i] in "\"'":
            quote = text[i]
            end = text.find(quote, i + 1)
            if end < 0:
                return None, i
            parts.append(text[i + 1:end])
            i = end + 1
        else:
            m = _BARE.match(text, i)
            if not m:
                return None, i
            parts.append(m.group())
            i = m.end()
        while i < len(text) and text[i] in " \t":
            i += 1
        if i < len(text) and text[i] == ".":
            i += 1
            continue
        return tuple(parts), i


def _inline_keys(text, i):
    """Keys of an inline table `{k = v, ...}` starting at text[i] (first level only)."""
    keys = []
    depth = 0
    expect_key = False
    j = i
    while j < len(text):
        ch = text[j]
        if ch in "\"'":
            end = text.find(ch, j + 1)
            if expect_key and depth == 1:
                keys.append(text[j + 1:end])
                expect_key = False
            j = (end if end >= 0 else len(text)) + 1
            continue
        if ch in "{[":
            depth += 1
            expect_key = ch == "{" and depth == 1
        elif ch in "}]":
            depth -= 1
            if depth == 0:
                break
        elif ch == "," and depth == 1:
            expect_key = True
        elif expect_key and depth == 1 and _BARE.match(ch):
            m = _BARE.match(text, j)
            keys.append(m.group())
            expect_key = False
            j = m.end()
            continue
        j += 1
    return keys


def key_lines(text):
    """Dotted key path (tuple) -> 1-based line number of its definition."""
    lines = {}
    table = ()
    depth = 0  # open brackets of a multi-line value
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if depth > 0:
            depth += stripped.count("[") + stripped.count("{") - stripped.count("]") - stripped.count("}")
            continue
        if not stripped or stripped.startswith("#"):
            continue
        if stripped.startswith("["):
            inner = stripped.lstrip("[")
            key, _ = _dotted_key(inner, 0)
            if key:
                table = key
                for k in range(1, len(key) + 1):
                    lines.setdefault(key[:k], number)
            continue
        key, i = _dotted_key(line, 0)
        if not key or i >= len(line) or line[i] != "=":
            continue
        path = table + key
        for k in range(len(table) + 1, len(path) + 1):
            lines.setdefault(path[:k], number)
        value = line[i + 1:].split("#", 1)[0].strip() if '"' not in line[i + 1:] else line[i + 1:].strip()
        if value.startswith("{"):
            for sub in _inline_keys(value, 0):
                lines.setdefault(path + (sub,), number)
        depth = value.count("[") + value.count("{") - value.count("]") - value.count("}")
        depth = max(depth, 0)
    return lines


def line_of(lines, path):
    """The line of `path`, or of its longest defined prefix; None when nothing matches."""
    path = tuple(path)
    while path:
        if path in lines:
            return lines[path]
        path = path[:-1]
    return None
