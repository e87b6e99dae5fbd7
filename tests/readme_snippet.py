"""The README's code block after a marker comment is part of a file the tests compile and
run: each of its non-blank lines, trimmed, must be a line of that file, in the same order.

    python3 readme_snippet.py README.md MARKER SOURCE
"""
import re
import sys


def main(readme, marker, source):
    text = open(readme, encoding="utf-8").read()
    match = re.search(r"^<!--[^\n]*" + re.escape(marker) + r"[^\n]*-->\n```\w*\n(.*?)^```", text, re.S | re.M)
    if not match:
        sys.exit(f"{readme}: no code block after a comment naming {marker}")
    wanted = [line.strip() for line in match.group(1).splitlines() if line.strip()]
    have = [line.strip() for line in open(source, encoding="utf-8")]
    at = 0
    for line in wanted:
        try:
            at = have.index(line, at) + 1
        except ValueError:
            sys.exit(f"{readme}: the block after the {marker} comment has a line that {source} does not "
                     f"(in this order): {line}")
    print(f"{readme}: the {len(wanted)} lines of the block are in {source}")


if __name__ == "__main__":
    main(*sys.argv[1:])
