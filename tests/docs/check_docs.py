#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Everything the project cites is in the repository, and the guide's commands are ones `duet` accepts.

  check_docs.py ROOT DUET   walks README.md, docs/ and the sources under ROOT and fails on
    - a relative Markdown link whose target does not exist (README, docs/);
    - a cited `*.md` (in any file: comments, docs, scripts) that exists neither beside the file, nor at the root,
      nor in docs/;
    - an issue number in the guide's headings or prose ("issue #12": the guide is for users);
    - a `duet` command line in the guide's shell blocks whose verb `duet --help` does not list, or with an option
      that no part of the command line interface accepts (the options the CLI's sources name).
  check_docs.py --self-test DUET   plants a dead link, a missing cited file and a wrong option in a scratch tree
    and checks that each is found.
"""
import os
import re
import subprocess
import sys
import tempfile

SOURCE_DIRS = ["libs", "components", "tools", "tests", "bench", "scripts", "config", "deployments", "cmake", "idl", "proto",
               "docker", "docs", ".ci"]
SOURCE_EXT = (".cpp", ".hpp", ".h", ".c", ".py", ".mjs", ".js", ".cmake", ".txt", ".yaml", ".yml", ".sh", ".md", ".idl",
              ".proto", ".html", "")
SKIP_DIRS = {"node_modules", "vendor", "build", "build-minimal", ".git", "out"}
# Options the command line interface accepts: string literals "--x" in these sources.
CLI_SOURCES = ["libs/cli", "components/lockstep/src", "tools/duet", "libs/view/src", "bench"]


def files(root):
    yield os.path.join(root, "README.md")
    for d in SOURCE_DIRS:
        for base, dirs, names in os.walk(os.path.join(root, d)):
            dirs[:] = [x for x in dirs if x not in SKIP_DIRS]
            for n in names:
                if n.endswith(SOURCE_EXT) and not n.endswith((".png", ".mcap")):
                    yield os.path.join(base, n)


def guide(root):
    yield os.path.join(root, "README.md")
    for n in sorted(os.listdir(os.path.join(root, "docs"))):
        if n.endswith(".md"):
            yield os.path.join(root, "docs", n)


def read(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except (UnicodeDecodeError, FileNotFoundError, IsADirectoryError):
        return ""


def dead_links(root):
    for path in guide(root):
        for n, line in enumerate(read(path).split("\n"), 1):
            for target in re.findall(r"\]\(([^)\s]+)\)", line):
                if re.match(r"^(https?:|mailto:|#)", target):
                    continue
                target = target.split("#")[0]
                if not os.path.exists(os.path.join(os.path.dirname(path), target)):
                    yield f"{os.path.relpath(path, root)}:{n}: link to '{target}', which does not exist"


def missing_citations(root):
    for path in files(root):
        if os.path.abspath(path) == os.path.abspath(__file__):
            continue  # its self-test plants missing names on purpose
        text = read(path)
        for n, line in enumerate(text.split("\n"), 1):
            for cited in re.findall(r"(?<![\w/.:-])([\w./-]*[A-Za-z0-9_-]\.md)\b", line):
                if "://" in line and re.search(r"https?://\S*" + re.escape(cited), line):
                    continue
                here = os.path.dirname(path)
                if any(os.path.exists(os.path.join(b, cited)) for b in (here, root, os.path.join(root, "docs"))):
                    continue
                yield f"{os.path.relpath(path, root)}:{n}: cites '{cited}', which is not in the repository"


def issue_numbers(root):
    for path in guide(root):
        for n, line in enumerate(read(path).split("\n"), 1):
            if re.search(r"\bissue #\d+", line, re.I):
                yield f"{os.path.relpath(path, root)}:{n}: an issue number in the guide ('{line.strip()[:80]}')"


def cli_options(root):
    opts = set()
    for d in CLI_SOURCES:
        for base, dirs, names in os.walk(os.path.join(root, d)):
            for n in names:
                if n.endswith((".cpp", ".hpp")):
                    opts |= set(re.findall(r'"(--[a-z][a-z0-9-]*)', read(os.path.join(base, n))))
    return opts


def shell_lines(text):
    inside = False
    for n, line in enumerate(text.split("\n"), 1):
        if line.startswith("```"):
            inside = line.strip() in ("```sh", "```bash", "```shell") and not inside
            continue
        if inside:
            yield n, line


def bad_commands(root, duet):
    help_text = subprocess.run([duet, "--help"], capture_output=True, text=True).stdout + \
        subprocess.run([duet, "--help"], capture_output=True, text=True).stderr
    verbs = set()
    for first, second in re.findall(r"^\s{2}([a-z][a-z_]*)(?:\s+([a-z][a-z_]*))?", help_text, re.M):
        verbs.add(first)
        if second:
            verbs.add(f"{first} {second}")
    options = cli_options(root)
    for path in guide(root):
        for n, line in shell_lines(read(path)):
            code = line.split(" #")[0]
            for m in re.finditer(r"(?:^|[\s|;&(])(?:build/tools/duet/)?duet\s+([a-z][a-z_]*)((?:\s+[a-z][a-z_]*)?)([^|;&#]*)", code):
                verb, sub, rest = m.group(1), m.group(2).strip(), m.group(3)
                if verb not in verbs:
                    yield f"{os.path.relpath(path, root)}:{n}: `duet {verb}` is not a verb `duet --help` lists"
                for opt in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", rest):
                    if opt not in options:
                        yield f"{os.path.relpath(path, root)}:{n}: `duet {verb}` given {opt}, which no duet verb accepts"


def bad_verb_help(root, duet):
    """`duet help VERB` for every verb of the overview: its synopsis and an example whose options duet accepts."""
    overview = subprocess.run([duet, "--help"], capture_output=True, text=True).stdout
    options = cli_options(root)
    for name in re.findall(r"^  ([a-z][a-z_]*(?: [a-z][a-z_]*)?)\s{2,}", overview, re.M):
        r = subprocess.run([duet, "help"] + name.split(), capture_output=True, text=True)
        example = re.search(r"example: (.*duet .*)", r.stdout)
        if r.returncode != 0 or not example or not r.stdout.startswith("duet " + name):
            yield f"`duet help {name}`: no synopsis and example (exit {r.returncode})"
            continue
        for opt in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", example.group(1)):
            if opt not in options:
                yield f"`duet help {name}`: its example gives {opt}, which no duet verb accepts"


def check(root, duet):
    problems = list(dead_links(root)) + list(missing_citations(root)) + list(issue_numbers(root)) + list(bad_commands(root, duet))
    if os.path.isdir(os.path.join(root, "libs", "cli", "src")):  # (not in the self-test's scratch tree)
        problems += list(bad_verb_help(root, duet))
    for p in problems:
        print(p, file=sys.stderr)
    return problems


def self_test(duet):
    with tempfile.TemporaryDirectory() as t:
        os.makedirs(os.path.join(t, "docs"))
        os.makedirs(os.path.join(t, "libs", "cli"))
        open(os.path.join(t, "libs", "cli", "x.cpp"), "w").write('// see docs/here.md\nif (a == "--port") {}\n')
        open(os.path.join(t, "docs", "here.md"), "w").write("# here\n")
        # The planted names are made from the scratch folder's random name, so they exist nowhere.
        token = os.path.basename(t).lstrip("tmp").upper() or "X"
        gone, cited = f"docs/gone-{token}" + ".md", f"NOWHERE-{token}" + ".md"
        open(os.path.join(t, "README.md"), "w").write(
            f"[ok](docs/here.md) [dead]({gone})\n\nSee {cited}.\n\n```sh\nduet view --port 1\nduet view --frobnicate 2\n```\n")
        found = check(t, duet)
        want = [f"link to '{gone}'", f"cites '{cited}'", "given --frobnicate"]
        missing = [w for w in want if not any(w in p for p in found)]
        extra = [p for p in found if not any(w in p for w in want) and gone not in p]
        if missing or extra:
            print(f"self-test: not found {missing}; unexpected {extra}", file=sys.stderr)
            return 1
        print("self-test: a planted dead link, a missing cited file and a wrong option are each found")
        return 0


if __name__ == "__main__":
    if sys.argv[1] == "--self-test":
        sys.exit(self_test(sys.argv[2]))
    problems = check(sys.argv[1], sys.argv[2])
    print(f"docs: {len(problems)} problem(s)")
    sys.exit(1 if problems else 0)
