#!/usr/bin/env python3
"""test_man.py - every option of each command's --help is in its man page,
and man renders every page without a warning.

    python3 tests/test_man.py STRAPSIM MANDIR     the built pages (doc/man/meson.build)
    python3 tests/test_man.py --self-test         the check fails on a page missing an option

An option is a word "-x" or "--long-name" at the start of a --help entry
("  -o, --output DIR ..."), as getopt takes it. In the page it must appear
as roff writes it ("\\-o, \\-\\-output"), so a page generated from an older
--help, or written by hand, fails once an option is added.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile



def commands_of(exe):
    """The commands `strapsim --help` lists (a new command without a page fails the check)."""
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    listed = out.split("commands:", 1)[1] if "commands:" in out else ""
    return [m.group(1) for m in re.finditer(r"^  ([a-z]+)\s", listed, re.M)]

OPTION = re.compile(r"^\s{2,8}((?:-[A-Za-z?], )?--[a-z][a-z0-9-]*|-[A-Za-z?])\b", re.M)


def options_of(help_text):
    """The option words of a --help text: {"-o", "--output", ...}."""
    out = set()
    for m in OPTION.finditer(help_text):
        for word in m.group(1).split(", "):
            out.add(word)
    return out


def missing_options(help_text, page_text):
    page = page_text.replace("\\-", "-")
    return sorted(o for o in options_of(help_text) if not re.search(re.escape(o) + r"\b", page))


def render_warnings(page_path):
    """man's warnings for the page ('' when clean); None when man is not installed."""
    if shutil.which("man") is None:
        return None
    r = subprocess.run(["man", "--warnings", "-l", page_path], capture_output=True, text=True,
                       env=dict(os.environ, MANWIDTH="80", MAN_KEEP_FORMATTING="0"))
    if r.returncode != 0:
        return "exit %d: %s" % (r.returncode, r.stderr)
    return r.stderr.strip()


def check(exe, mandir):
    bad = 0
    checked = 0
    commands = commands_of(exe)
    for cmd in ["strapsim"] + commands:
        argv = [exe, "--help"] if cmd == "strapsim" else [exe, cmd, "--help"]
        help_text = subprocess.run(argv, capture_output=True, text=True, check=True).stdout
        page = os.path.join(mandir, ("strapsim" if cmd == "strapsim" else "strapsim-" + cmd) + ".1")
        if not os.path.exists(page):
            print("%s: no page for `%s` (doc/man/meson.build, doc/man/%s.md)" %
                  (page, cmd, os.path.basename(page)[:-2]))
            bad += 1
            continue
        with open(page, encoding="utf-8") as f:
            text = f.read()
        opts = options_of(help_text)
        checked += len(opts)
        for o in missing_options(help_text, text):
            print("%s: option %s of `%s --help` is not in the page" % (page, o, cmd))
            bad += 1
        w = render_warnings(page)
        if w:
            print("%s: man warns: %s" % (page, w))
            bad += 1
    print("%d options checked in %d pages, %d problems" % (checked, len(commands) + 1, bad))
    return 1 if bad or len(commands) < 10 or checked < len(commands) else 0


def self_test():
    help_text = ("usage: strapsim x [options]\n\noptions:\n"
                 "  -o, --output DIR   a\n      --plot         b\n  -h, --help   c\n")
    page_ok = ".TP\n\\fB\\-o, \\-\\-output DIR\\fR\n.TP\n\\-\\-plot\n.TP\n\\-h, \\-\\-help\n"
    page_bad = page_ok.replace("\\-\\-plot", "")
    ok = (options_of(help_text) == {"-o", "--output", "--plot", "-h", "--help"}
          and missing_options(help_text, page_ok) == []
          and missing_options(help_text, page_bad) == ["--plot"])
    d = tempfile.mkdtemp()
    try:
        broken = os.path.join(d, "x.1")
        with open(broken, "w") as f:
            f.write('.TH X 1\n.SH NAME\nx \\- y\n.BOGUS\n')
        w = render_warnings(broken)
        ok = ok and (w is None or w != "")  # an unknown request must warn
    finally:
        shutil.rmtree(d)
    print("ok: the check finds a missing option and a page man warns about" if ok else
          "FAIL: the check missed a planted problem")
    return 0 if ok else 1


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    if len(sys.argv) != 3:
        sys.stderr.write("usage: test_man.py STRAPSIM MANDIR | --self-test\n")
        sys.exit(2)
    sys.exit(check(sys.argv[1], sys.argv[2]))
