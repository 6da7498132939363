"""tests/readme_table.py: measured tables go between their README markers and nowhere else."""

import re

import pytest

from readme_table import README, last_table, replace, section

TEXT = """intro
<!-- table:demo (written by some command) -->
| old |
<!-- /table:demo -->
outro
"""


def test_replace_rewrites_only_the_marked_lines():
    out = replace(TEXT, "demo", "| a |\n|---|\n| 1 |\n")
    assert out == TEXT.replace("| old |\n", "| a |\n|---|\n| 1 |\n")
    assert section(out, "demo") == "| a |\n|---|\n| 1 |\n"


def test_a_missing_section_is_an_error_not_a_silent_no_op():
    with pytest.raises(KeyError):
        replace(TEXT, "other", "| x |")


def test_last_table_takes_the_final_markdown_table_of_a_command_output():
    output = "| first |\n|---|\nsome log line\n| second |\n|---|\n| 2 |\ndone\n"
    assert last_table(output) == "| second |\n|---|\n| 2 |"
    with pytest.raises(ValueError):
        last_table("no table here\n")


def test_every_readme_section_holds_a_table():
    text = README.read_text(encoding="utf-8")
    names = re.findall(r"<!-- table:([\w-]+)", text)
    assert {
        "three-fmu-loop", "finger-step", "finger-step-instructions", "lmi-bench", "fuzz", "memcheck",
        "soak",
    } <= set(names)
    for name in names:
        lines = section(text, name).splitlines()
        assert len(lines) >= 3 and all(line.startswith("|") for line in lines), (
            f"README table {name!r} is empty or not a table: run the command its marker names")
