#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Checks every fuzzyq command line that README.md and docs/**/*.md show, against the fuzzyq
binary itself:

    check_doc_commands.py FUZZYQ ROOT

- a concrete command in a code block must parse: it is run with FUZZYQ_PARSE_ONLY=1, which stops
  fuzzyq after the parse, and must exit 0;
- a synopsis (a line with [optional] parts, alternatives a|b, ... or placeholders such as DIR)
  and a command named in the prose (in backticks, often a fragment such as `fuzzyq solve --out`)
  cannot run, so each --flag it names must be one the subcommand's --help lists.

Prints every failure with its file and line, and exits 1 when there is any.
"""
import os
import re
import shlex
import subprocess
import sys

fuzzyq, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
PROGRAM = re.compile(r"^(?:mpirun\s+(?:-\S+\s+\S+\s+)*)?(?:\S*/)?fuzzyq\s")
PLACEHOLDER = re.compile(r"[\[\]|]|\.\.\.|\b[A-Z][A-Z0-9_]*\b|<[a-z]")


def subcommands():
    """The subcommands `fuzzyq --help` lists (its "Subcommands:" section), so that a new one needs
    no edit here."""
    text = subprocess.run([fuzzyq, "--help"], capture_output=True, text=True).stdout
    section = text.split("Subcommands:", 1)[1] if "Subcommands:" in text else ""
    return {line.split()[0] for line in section.splitlines() if line.startswith("  ") and line.split()}


SUBCOMMANDS = subcommands()
if "solve" not in SUBCOMMANDS:
    sys.exit(f"FAIL: `{fuzzyq} --help` lists no subcommands ({sorted(SUBCOMMANDS)})")


def doc_files():
    yield os.path.join(root, "README.md")
    for base, _, files in os.walk(os.path.join(root, "docs")):
        for f in sorted(files):
            if f.endswith(".md"):
                yield os.path.join(base, f)


def commands(path):
    """(line number, command text) of every fuzzyq command in the file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    fenced = False
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("```"):
            fenced = not fenced
            i += 1
            continue
        if fenced:
            text, start = line.strip(), i
            if text.startswith("$ "):
                text = text[2:]
            while text.endswith("\\") and i + 1 < len(lines):
                i += 1
                text = text[:-1] + " " + lines[i].strip()
            if PROGRAM.match(text + " "):
                yield start + 1, text, True
        else:
            for span in re.findall(r"`([^`]+)`", line):
                if PROGRAM.match(span + " ") and len(span.split()) > 1:
                    yield i + 1, span, False
        i += 1


def strip_comment(text):
    out, quote = [], None
    for k, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c == "#" and (k == 0 or text[k - 1].isspace()):
            break
        out.append(c)
    return "".join(out).strip()


help_cache = {}


def help_of(sub):
    """The --help of a subcommand: a name, or a tuple of nested ones (study consistency)."""
    if sub not in help_cache:
        names = list(sub) if isinstance(sub, tuple) else [sub]
        r = subprocess.run([fuzzyq, *names, "--help"], capture_output=True, text=True)
        help_cache[sub] = r.stdout
    return help_cache[sub]


failures = []
checked = 0
for path in doc_files():
    rel = os.path.relpath(path, root)
    for number, text, runnable in commands(path):
        text = strip_comment(text)
        where = f"{rel}:{number}: {text}"
        try:
            tokens = shlex.split(text)
        except ValueError as e:
            failures.append(f"{where}: does not split as a shell line ({e})")
            continue
        # The program and what follows it; environment assignments and mpirun's own flags go.
        k = next(j for j, t in enumerate(tokens) if re.search(r"(^|/)fuzzyq$", t))
        args = [t for t in tokens[k + 1:]]
        if "|" in args or ">" in args or "&&" in args:  # a pipeline: only the fuzzyq part
            cut = min(args.index(s) for s in ("|", ">", "&&") if s in args)
            args = args[:cut]
        sub = next((a for a in args if not a.startswith("-")), None)
        checked += 1
        if not runnable or PLACEHOLDER.search(" ".join(args)):
            if sub not in SUBCOMMANDS:
                failures.append(f"{where}: no subcommand of fuzzyq")
                continue
            positional = [a for a in args if not a.startswith("-")]
            listed = help_of(tuple(positional[:2]) if sub == "study" and len(positional) > 1
                             else sub)
            for a in args:
                for part in a.strip("[]()").split("|"):
                    if not part.startswith("--"):
                        continue
                    flag = part.split("=")[0].rstrip(",]")
                    if not re.search(re.escape(flag) + r"(?![\w-])", listed):
                        failures.append(f"{where}: fuzzyq {sub} has no option {flag}")
            continue
        r = subprocess.run([fuzzyq] + args, cwd=root, capture_output=True, text=True,
                           env=dict(os.environ, FUZZYQ_PARSE_ONLY="1"))
        if r.returncode != 0:
            said = (r.stderr or r.stdout).strip().splitlines()
            failures.append(f"{where}: exits {r.returncode}: {said[0] if said else ''}")

for f in failures:
    print("FAIL", f)
print(f"{checked} command lines in the docs checked, {len(failures)} wrong")
sys.exit(1 if failures else 0)
