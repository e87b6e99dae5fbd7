"""The importer table (docs/reference.md) lists exactly the exports the tests load
(tools/make_export_fixtures.py --list), with the same descriptions.

    python3 readme_importer_table.py docs/reference.md "<the script's --list output file>"
"""
import re
import sys


def main(readme, listing):
    text = open(readme, encoding="utf-8").read()
    match = re.search(r"<!-- importer table:[^\n]*-->\n\| export[^\n]*\n\|---\|---\|\n((?:\|[^\n]*\n)*)", text)
    if not match:
        sys.exit(f"{readme}: no importer table after its marker comment")
    rows = []
    for line in match.group(1).splitlines():
        name, what = line.strip("|\n").split(" | ", 1)
        rows.append((name.strip().strip("`"), what.strip()))
    want = [tuple(line.split("\t", 1)) for line in open(listing, encoding="utf-8").read().splitlines() if line]
    if rows != want:
        missing = [w[0] for w in want if w not in rows]
        extra = [r[0] for r in rows if r not in want]
        sys.exit(f"{readme}: the importer table differs from the tested exports: missing or changed {missing}, "
                 f"not tested {extra}")
    print(f"{readme}: the importer table lists the {len(rows)} tested exports")


if __name__ == "__main__":
    main(*sys.argv[1:])
