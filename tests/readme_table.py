"""Writes a measured table into README.md between its markers, so README figures are the
ones the measuring command printed:

    <!-- table:NAME (written by COMMAND) -->
    ...
    <!-- /table:NAME -->

    COMMAND | python3 tests/readme_table.py NAME    # or from Python: write(NAME, table)

From standard input it takes the last markdown table (the last run of lines starting with
"|"), echoing everything it read, so a measuring command's whole output can be piped in.
"""

import re
import sys
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def _pattern(name):
    return re.compile(
        rf"(<!-- table:{re.escape(name)}\b[^\n]*-->\n)(.*?)(<!-- /table:{re.escape(name)} -->)",
        re.S)


def section(text, name):
    """The lines between the markers of `name` in `text`."""
    m = _pattern(name).search(text)
    if not m:
        raise KeyError(f"README has no <!-- table:{name} --> ... <!-- /table:{name} --> markers")
    return m.group(2)


def replace(text, name, table):
    """`text` with the lines between the markers of `name` replaced by `table`."""
    section(text, name)  # raises without markers
    return _pattern(name).sub(lambda m: m.group(1) + table.rstrip("\n") + "\n" + m.group(3), text, count=1)


def write(name, table, readme=README):
    """Rewrites the section `name` of `readme` with `table`."""
    readme = Path(readme)
    readme.write_text(replace(readme.read_text(encoding="utf-8"), name, table), encoding="utf-8")
    print(f"wrote table {name!r} into {readme}")


def last_table(text):
    """The last run of lines that start with "|" in `text`."""
    blocks, current = [], []
    for line in text.splitlines():
        if line.startswith("|"):
            current.append(line)
        elif current:
            blocks.append(current)
            current = []
    if current:
        blocks.append(current)
    if not blocks:
        raise ValueError("no markdown table in the input")
    return "\n".join(blocks[-1])


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    text = sys.stdin.read()
    sys.stdout.write(text)
    write(sys.argv[1], last_table(text))
