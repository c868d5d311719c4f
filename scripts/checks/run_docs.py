#!/usr/bin/env python3
"""Runs every fenced shell command of README.md and docs/*.md, so that the docs stay true.

usage: scripts/checks/run_docs.py SOURCE_DIR BUILD_DIR [--list] [--budget SECONDS]

A block is run when its info string is bash, sh, shell or console (in a console block only
the `$ ` lines and their `\\` continuations are commands; the rest is output). A marker on the
line right before the opening fence changes that:
    <!-- docs-run: skip, REASON -->    not run (long, needs a cluster, installs packages, ...)
    <!-- docs-run: timeout 300 -->     run with a timeout of 300 s instead of 120 s
Each block runs with `bash -euo pipefail` in a fresh scratch folder holding `build` (a link to
BUILD_DIR), a copy of `results` (commands may write there; the checkout stays clean) and links
to `scripts`, `examples` and `tests/data`; `hopper` is on PATH and PYTHONPATH=BUILD_DIR/python.
Unlabelled blocks that look like commands are reported so that they get a label.

Prints one line per block (file:line, PASS/FAIL/SKIP, seconds), for a failure the command,
its exit status and the last 20 lines of output; exits 1 if a block failed, a marker is
malformed or the run took longer than the budget. Standard library only.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SHELL_LANGUAGES = {"bash", "sh", "shell", "console"}
# First words of an unlabelled block that is probably a command someone forgot to label.
COMMAND_PREFIXES = ("hopper ", "build/", "bash ", "cmake ", "mpirun", "#!/bin/")
FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})(?P<info>.*)$")
MARKER = re.compile(r"^\s*<!--\s*docs-run:(?P<body>.*?)-->\s*$")
DEFAULT_TIMEOUT_S = 120
# Twice the ~90 s the run blocks may take on an idle 2-core machine: ctest runs other tests
# beside this one.
DEFAULT_BUDGET_S = 180
TAIL_LINES = 20
# Printed by the ERR trap so that a failure names the command and its line in the block.
FAILED_TAG = "docs-run-failed:"
ERR_TRAP = "trap 'echo \"%s $? $((LINENO - 1)) $BASH_COMMAND\" >&2' ERR\n" % FAILED_TAG


class Block:
    def __init__(self, path, line, language, lines):
        self.path = path          # relative to the source folder
        self.line = line          # line of the opening fence, 1-based
        self.language = language  # first word of the info string, lower case ("" if none)
        self.lines = lines        # (line number, text) of the contents
        self.skip_reason = None
        self.timeout_s = DEFAULT_TIMEOUT_S

    @property
    def where(self):
        return "%s:%d" % (self.path, self.line)

    @property
    def runnable(self):
        return self.language in SHELL_LANGUAGES

    def commands(self):
        """(line number, text) of what bash runs."""
        if self.language != "console":
            return self.lines
        commands, continued = [], False
        for number, text in self.lines:
            if continued or text.startswith("$ "):
                commands.append((number, text if continued else text[2:]))
                continued = text.endswith("\\")
        return commands

    def looks_like_command(self):
        first = next((text.strip() for _, text in self.lines if text.strip()), "")
        return first.startswith(COMMAND_PREFIXES)


def parse_marker(body):
    """(skip reason or None, timeout or None) of a marker's text; raises ValueError."""
    body = body.strip()
    if body == "skip" or body.startswith("skip,") or body.startswith("skip "):
        reason = body[len("skip"):].lstrip(",").strip()
        if not body.startswith("skip,") or not reason:
            raise ValueError("a skip marker needs a reason: <!-- docs-run: skip, REASON -->")
        return reason, None
    timeout = re.fullmatch(r"timeout\s+(\d+)", body)
    if timeout and int(timeout.group(1)) > 0:
        return None, int(timeout.group(1))
    raise ValueError("unknown docs-run marker %r (skip, REASON | timeout SECONDS)" % body)


def read_blocks(source_dir, relative_path, errors):
    """The fenced blocks of one Markdown file; malformed markers are appended to errors."""
    with open(os.path.join(source_dir, relative_path), encoding="utf-8") as f:
        text_lines = f.read().split("\n")
    blocks, open_block, closing, pending_marker = [], None, None, None
    for index, text in enumerate(text_lines):
        number = index + 1
        fence = FENCE.match(text)
        if open_block is not None:
            if fence and fence.group("fence").startswith(closing) and not fence.group("info").strip():
                blocks.append(open_block)
                open_block = None
            else:
                open_block.lines.append((number, text))
            continue
        if fence:
            info = fence.group("info").strip().lower()
            open_block = Block(relative_path, number, info.split()[0] if info else "", [])
            closing = fence.group("fence")
            if pending_marker is not None:
                apply_marker(open_block, pending_marker, errors)
            pending_marker = None
            continue
        if pending_marker is not None:
            errors.append("%s:%d: a docs-run marker must be the line right before a fence"
                          % (relative_path, pending_marker[0]))
        marker = MARKER.match(text)
        pending_marker = (number, marker.group("body")) if marker else None
    if open_block is not None:
        errors.append("%s: unclosed fence" % open_block.where)
    return blocks


def apply_marker(block, marker, errors):
    number, body = marker
    try:
        block.skip_reason, timeout = parse_marker(body)
    except ValueError as error:
        errors.append("%s:%d: %s" % (block.path, number, error))
        # Not run: the marker may have been meant to skip a long block.
        block.skip_reason = "malformed docs-run marker"
        return
    if timeout is not None:
        block.timeout_s = timeout
    if not block.runnable:
        errors.append("%s:%d: docs-run marker on a block that is not run (info string %r)"
                      % (block.path, number, block.language))


def doc_files(source_dir):
    docs = os.path.join(source_dir, "docs")
    names = sorted(n for n in os.listdir(docs) if n.endswith(".md"))
    return ["README.md"] + [os.path.join("docs", n) for n in names]


def make_scratch(source_dir, build_dir):
    """A folder with work/ (the block's working folder) and bin/ (hopper for PATH)."""
    root = tempfile.mkdtemp(prefix="hopper-docs-")
    work = os.path.join(root, "work")
    os.makedirs(os.path.join(work, "tests"))
    os.symlink(build_dir, os.path.join(work, "build"))
    shutil.copytree(os.path.join(source_dir, "results"), os.path.join(work, "results"),
                    symlinks=True)
    for read_only in ("scripts", "examples", os.path.join("tests", "data")):
        os.symlink(os.path.join(source_dir, read_only), os.path.join(work, read_only))
    os.mkdir(os.path.join(root, "bin"))
    os.symlink(os.path.join(build_dir, "hopper"), os.path.join(root, "bin", "hopper"))
    return root, work


def run_block(block, source_dir, build_dir):
    """(passed, seconds, report lines) of one block run in its own scratch folder."""
    commands = block.commands()
    root, work = make_scratch(source_dir, build_dir)
    env = dict(os.environ)
    env["PATH"] = os.path.join(root, "bin") + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = os.path.join(build_dir, "python")
    script = os.path.join(root, "block.sh")
    with open(script, "w", encoding="utf-8") as f:
        f.write(ERR_TRAP + "".join(text + "\n" for _, text in commands))
    start = time.monotonic()
    # A session of its own, so that a timeout also ends what the block started (mpirun ranks).
    process = subprocess.Popen(["bash", "-euo", "pipefail", script], cwd=work, env=env,
                               stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=block.timeout_s)
        status = "exit status %d" % process.returncode
    except subprocess.TimeoutExpired:
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:  # ended in the meantime
            pass
        output, _ = process.communicate()
        status = "timed out after %d s" % block.timeout_s
    seconds = time.monotonic() - start
    shutil.rmtree(root, ignore_errors=True)
    if process.returncode == 0:
        return True, seconds, []
    output_lines = output.decode("utf-8", "replace").splitlines()
    report = ["    command: %s" % failed_command(output_lines, commands, block), "    " + status]
    shown = [line for line in output_lines if not line.startswith(FAILED_TAG)]
    report += ["    | " + line for line in shown[-TAIL_LINES:]]
    return False, seconds, report


def failed_command(output_lines, commands, block):
    """file:line and text of the command the ERR trap named, else the whole block."""
    for line in reversed(output_lines):
        if line.startswith(FAILED_TAG):
            parts = line.split(" ", 3)
            index = int(parts[2]) - 1
            if 0 <= index < len(commands):
                # bash may name a later line of a command continued with `\`: go to its first.
                while index > 0 and commands[index - 1][1].endswith("\\"):
                    index -= 1
                return "%s:%d: %s" % (block.path, commands[index][0],
                                      parts[3] if len(parts) > 3 else "")
    return "; ".join(text for _, text in commands)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("source_dir")
    parser.add_argument("build_dir")
    parser.add_argument("--list", action="store_true", help="list the blocks, run nothing")
    parser.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S,
                        help="seconds all run blocks may take together (default %(default)s)")
    args = parser.parse_args()
    source_dir, build_dir = os.path.abspath(args.source_dir), os.path.abspath(args.build_dir)

    errors, blocks = [], []
    for path in doc_files(source_dir):
        blocks += read_blocks(source_dir, path, errors)
    for block in blocks:
        if not block.language and block.looks_like_command():
            print("%s: NOTE unlabelled block that looks like a command: label it "
                  "(bash, or text if it is not one)" % block.where)
    for error in errors:
        print("ERROR " + error)

    failed, total_s, slowest = 0, 0.0, []
    for block in (b for b in blocks if b.runnable):
        if args.list:
            status = ("skip (%s)" % block.skip_reason if block.skip_reason is not None
                      else "run (%s, timeout %d s)" % (block.language, block.timeout_s))
            print("%s %s" % (block.where, status))
            continue
        if block.skip_reason is not None:
            print("%s SKIP (%s)" % (block.where, block.skip_reason))
            continue
        if total_s > args.budget:
            print("%s FAIL not run: the budget of %.0f s is spent" % (block.where, args.budget))
            failed += 1
            continue
        passed, seconds, report = run_block(block, source_dir, build_dir)
        total_s += seconds
        slowest.append((seconds, block.where))
        print("%s %s %.1f s" % (block.where, "PASS" if passed else "FAIL", seconds), flush=True)
        for line in report:
            print(line)
        failed += not passed
    if args.list:
        return 1 if errors else 0
    print("total %.1f s of a %.0f s budget (slowest: %s)" % (
        total_s, args.budget,
        ", ".join("%s %.1f s" % (w, s) for s, w in sorted(slowest, reverse=True)[:3])))
    if total_s > args.budget:
        print("over budget: mark long blocks <!-- docs-run: skip, long: ... -->")
    print("%d failed, %d errors" % (failed, len(errors)))
    return 1 if failed or errors or total_s > args.budget else 0


if __name__ == "__main__":
    sys.exit(main())
