"""Every `vkservo` command in a Markdown file's code blocks still parses: its subcommand
exists and each `--flag` it names is one the subcommand's `--help` lists. Scripts and
tools the blocks run (`bash scripts/x.sh`, `python3 tools/y.py`, `bench/z.sh`) exist.

    python3 readme_commands.py README.md path/to/vkservo SOURCE_DIR [more.md ...]
"""
import re
import subprocess
import sys

CALL = re.compile(r"(?:^|[\s;(&|])(?:\S*/)?vkservo\s+([a-z][a-z-]*)((?:\s+[^\s#;|&)]+)*)")
FLAG = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")
FILE = re.compile(r"(?:^|\s)((?:scripts|tools|bench)/[\w./-]+\.(?:sh|py))\b")


def code_blocks(text):
    """The lines of the shell code blocks (fences with no language or sh/bash/shell),
    continuation lines joined and comments dropped."""
    block, language = None, None
    for line in text.splitlines():
        fence = re.match(r"\s*```(\w*)", line)
        if fence and block is None:
            block, language = [], fence.group(1)
        elif fence:
            if language in ("", "sh", "bash", "shell"):
                for command in re.sub(r"\\\n\s*", " ", "\n".join(block)).splitlines():
                    yield re.sub(r"(^|\s)#.*$", "", command)
            block = None
        elif block is not None:
            block.append(line)


def subcommands(vkservo):
    """The subcommands `vkservo --help` lists (an unknown one's --help prints the main help)."""
    usage = subprocess.run([vkservo, "--help"], capture_output=True, text=True, check=True).stdout
    listing = usage.split("Subcommands:", 1)[1] if "Subcommands:" in usage else ""
    return set(re.findall(r"^\s+([a-z][a-z-]*)\s", listing, flags=re.M))


def help_text(vkservo, subcommand, cache):
    if subcommand not in cache:
        if "" not in cache:
            cache[""] = subcommands(vkservo)
        known = subcommand in cache[""]
        run = subprocess.run([vkservo, subcommand, "--help"], capture_output=True, text=True) if known else None
        cache[subcommand] = run.stdout if run and run.returncode == 0 else None
    return cache[subcommand]


def check(markdown, vkservo, source_dir):
    problems, cache, count = [], {}, 0
    for line in code_blocks(open(markdown, encoding="utf-8").read()):
        for path in FILE.findall(line):
            try:
                open(f"{source_dir}/{path}").close()
            except OSError:
                problems.append(f"{markdown}: `{line.strip()}` runs {path}, which is not in the source tree")
        for subcommand, rest in CALL.findall(line):
            count += 1
            usage = help_text(vkservo, subcommand, cache)
            if usage is None:
                problems.append(f"{markdown}: `{line.strip()}`: `vkservo {subcommand}` is not a subcommand")
                continue
            for flag in FLAG.findall(rest):
                if not re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", usage):
                    problems.append(f"{markdown}: `{line.strip()}`: `vkservo {subcommand}` has no option {flag}")
    return problems, count


def main(markdown, vkservo, source_dir, *more):
    problems, count = [], 0
    for md in (markdown, *more):
        p, n = check(md, vkservo, source_dir)
        problems += p
        count += n
    if problems:
        sys.exit("\n".join(problems))
    if count == 0:
        sys.exit(f"{markdown}: no vkservo command found in its code blocks (is the pattern stale?)")
    print(f"{count} vkservo commands checked against their --help")


if __name__ == "__main__":
    main(*sys.argv[1:])
