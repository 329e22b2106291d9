#!/usr/bin/env python3
"""Checks the shader trees of public engines and samples with `dxr-run check`.

The development corpus of issue-driven HLSL work: each entry file is checked with the include
dirs and defines its own build uses (listed in `entries.txt` beside this script), and the
acceptance per repository is printed with the causes of the rejections. The repositories' sources
stay outside the project: pass where they are.

    python3 tools/corpus/check_corpus.py --mirror DIR [--dxr-run target/release/dxr-run]

DIR holds each repository either checked out as DIR/owner/name, or as a bare git directory
DIR/owner+name/repo (its shader files are extracted to a scratch folder).
"""

import argparse
import collections
import os
import re
import shlex
import subprocess
import sys
import tempfile

SHADER_EXTENSIONS = {".hlsl", ".hlsli", ".h", ".fxh", ".usf", ".ush"}


def parse_entries(path):
    """Sections `[owner/name]` with lines `entry-path flags…`."""
    repos = collections.OrderedDict()
    current = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            m = re.fullmatch(r"\[([^\]]+)\]", line)
            if m:
                current = m.group(1)
                repos[current] = []
                continue
            if current is None:
                sys.exit(f"{path}: an entry before the first [owner/name] section: {line}")
            parts = shlex.split(line)
            repos[current].append((parts[0], parts[1:]))
    return repos


def repo_root(mirror, repo, scratch):
    owner, name = repo.split("/", 1)
    checkout = os.path.join(mirror, owner, name)
    if os.path.isdir(checkout):
        return checkout
    bare = os.path.join(mirror, f"{owner}+{name}", "repo")
    if not os.path.isdir(bare):
        return None
    out = os.path.join(scratch, f"{owner}+{name}")
    # Only shader sources are extracted, blob by blob: a snapshot may lack its large files.
    listing = subprocess.run(
        ["git", f"--git-dir={bare}", "ls-tree", "-r", "--name-only", "HEAD"],
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    paths = [p for p in listing if os.path.splitext(p)[1].lower() in SHADER_EXTENSIONS]
    batch = subprocess.Popen(
        ["git", f"--git-dir={bare}", "cat-file", "--batch"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
    )
    for p in paths:
        batch.stdin.write(f"HEAD:{p}\n".encode())
        batch.stdin.flush()
        header = batch.stdout.readline().split()
        if len(header) != 3 or header[1] != b"blob":
            continue
        data = batch.stdout.read(int(header[2]))
        batch.stdout.read(1)
        dest = os.path.join(out, p)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        with open(dest, "wb") as f:
            f.write(data)
    batch.stdin.close()
    batch.wait()
    return out


def first_error(stderr):
    """The first error line of a check."""
    for line in stderr.splitlines():
        m = re.match(r"error(\[E\d+\])?: (.*)", line)
        if m and not re.match(r"\d+ errors? ", m.group(2)):
            return line
    return "no error message"


def cause(line):
    """An error line with names and numbers replaced, so that alike errors count together."""
    text = re.sub(r" \(searched: .*\)", "", line)
    code, _, message = text.partition(": ")
    message = re.sub(r"`[^`]*`", "`…`", message)
    return f"{code.replace('error', '')}: {re.sub(r'[0-9]+', 'N', message)}"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mirror", required=True, help="where the repositories are")
    ap.add_argument("--dxr-run", default=os.path.join(here, "../../target/release/dxr-run"))
    ap.add_argument("--list", default=os.path.join(here, "entries.txt"))
    ap.add_argument("--verbose", action="store_true", help="print each file's first error")
    ap.add_argument("--warnings", action="store_true", help="print every warning")
    args = ap.parse_args()
    args.dxr_run = os.path.abspath(args.dxr_run)
    repos = parse_entries(args.list)
    causes = collections.Counter()
    warnings = collections.Counter()
    total = [0, 0, 0]
    with tempfile.TemporaryDirectory(prefix="dxr-corpus-") as scratch:
        print(f"{'repository':<44} {'accepted':>9} {'tried':>6} {'panics':>7}")
        for repo, entries in repos.items():
            root = repo_root(args.mirror, repo, scratch)
            if root is None:
                print(f"{repo:<44} {'(not in the mirror: skipped)':>24}")
                continue
            ok = panics = 0
            for entry, flags in entries:
                flags = [
                    os.path.join(root, f) if prev in ("-I",) else f
                    for prev, f in zip([None] + flags[:-1], flags)
                ]
                path = os.path.join(root, entry)
                try:
                    r = subprocess.run(
                        [args.dxr_run, "check", *flags, path],
                        capture_output=True,
                        text=True,
                        timeout=60,
                        cwd=os.path.dirname(path),
                    )
                    code, err = r.returncode, r.stderr
                except subprocess.TimeoutExpired:
                    code, err = -1, "error: timed out after 60 s"
                for w in re.findall(r"warning\[(W\d+)\]: ([^\n]*)", err):
                    warnings[w[0]] += 1
                    if args.warnings:
                        print(f"  {entry}: {w[0]}: {w[1]}")
                if code == 0:
                    ok += 1
                    continue
                if code == 101:
                    panics += 1
                    c = "panic: " + next(
                        (l for l in err.splitlines() if "panicked" in l), "panicked"
                    )
                else:
                    c = first_error(err)
                causes[cause(c)] += 1
                if args.verbose:
                    print(f"  {entry}: {c}")
            print(f"{repo:<44} {ok:>9} {len(entries):>6} {panics:>7}")
            total[0] += ok
            total[1] += len(entries)
            total[2] += panics
        print(f"{'all':<44} {total[0]:>9} {total[1]:>6} {total[2]:>7}")
        if warnings:
            print("\nwarnings: " + ", ".join(f"{w} ×{n}" for w, n in sorted(warnings.items())))
        if causes:
            print("\nfirst errors of the rejected files:")
            for c, n in causes.most_common():
                print(f"  {n:>3}  {c}")


if __name__ == "__main__":
    main()
