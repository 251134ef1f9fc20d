#!/usr/bin/env python3
"""mkman.py - one man page from a command's --help and its prose include.

    python3 mkman.py STRAPSIM COMMAND INCLUDE.md OUT.1 VERSION
    (COMMAND "strapsim" for the page of strapsim itself)

The --help text is the one source of the synopsis, the options and every
other block of the page (so a new option appears in the page at the next
build; tests/test_man.py checks it); INCLUDE.md adds what --help leaves out,
as "## SECTION" blocks of paragraphs (`code`, **bold**, fenced ``` blocks),
placed after the description (DESCRIPTION) or at the end (any other name).

The --help layout read: "usage: ..." lines (and their indented
continuations), description lines indented, then blocks headed by a
lower-case "name:" line at column 0 ("options:", "exit status: 0 ok, ..."),
whose entries are "  TERM   text" with the text in an aligned column.
"""
import re
import subprocess
import sys


def roff_text(s):
    """Escape plain text for roff: backslashes, hyphens, leading dots."""
    s = s.replace('\\', '\\e').replace('-', '\\-')
    return s


def roff_inline(s):
    """Escape and turn `code` and **bold** into bold."""
    out = []
    for i, part in enumerate(re.split(r'(`[^`]*`|\*\*[^*]*\*\*)', s)):
        if part.startswith('`') and part.endswith('`') and len(part) >= 2:
            out.append('\\fB' + roff_text(part[1:-1]) + '\\fR')
        elif part.startswith('**') and part.endswith('**') and len(part) >= 4:
            out.append('\\fB' + roff_text(part[2:-2]) + '\\fR')
        else:
            out.append(roff_text(part))
    return ''.join(out)


def line_start(s):
    """A roff line may not begin with . or ' (a request)."""
    return '\\&' + s if s[:1] in ('.', "'") else s


def run_help(exe, cmd):
    argv = [exe, '--help'] if cmd == 'strapsim' else [exe, cmd, '--help']
    return subprocess.run(argv, check=True, capture_output=True, text=True).stdout


HEADER = re.compile(r'^([a-z][a-z0-9 ]*(?:\([^)]*\))?):(.*)$')


def parse_help(text):
    """(usage lines, description lines, [(header, inline, [lines])])."""
    lines = text.rstrip('\n').split('\n')
    usage, desc, blocks = [], [], []
    i = 0
    while i < len(lines) and (lines[i].startswith('usage:') or
                              (usage and lines[i].lstrip().startswith('strapsim '))):
        usage.append(lines[i].replace('usage:', '', 1).strip())
        i += 1
    while i < len(lines) and not HEADER.match(lines[i]):
        desc.append(lines[i])
        i += 1
    for line in lines[i:]:
        m = HEADER.match(line)
        if m:
            name, inline = m.group(1), m.group(2).strip()
            if '(' in name:  # "outputs (all three unless ...)": the aside opens the block
                name, aside = name.split('(', 1)
                name, inline = name.strip(), ('(' + aside + ' ' + inline).strip()
            blocks.append((name, inline, []))
        else:
            blocks[-1][2].append(line)
    return usage, desc, blocks


def description_roff(lines):
    """Paragraphs of the description; lines indented deeper than the text stay as they are."""
    base = min((len(l) - len(l.lstrip()) for l in lines if l.strip()), default=0)
    out, verbatim = ['.PP'], False
    for line in lines:
        deeper = line.strip() and len(line) - len(line.lstrip()) > base
        if deeper != verbatim and line.strip():
            out += ['.nf', '.RS 2'] if deeper else ['.RE', '.fi']
            verbatim = deeper
        if not line.strip():
            if verbatim:
                out += ['.RE', '.fi']
                verbatim = False
            if out[-1] != '.PP':
                out.append('.PP')
        else:
            out.append(line_start(roff_text(line.strip()) if deeper else roff_inline(line.strip())))
    if verbatim:
        out += ['.RE', '.fi']
    return out


def entry_column(lines):
    """The most common column where an entry's text starts (after a 2+ space gap)."""
    cols = {}
    for line in lines:
        m = re.match(r'^  (\S.*?\S|\S)\s{2,}\S', line)
        if m:
            col = m.end() - 1
            cols[col] = cols.get(col, 0) + 1
    return max(cols, key=lambda c: (cols[c], -c)) if cols else None


def block_roff(inline, lines):
    """A help block as roff: .TP entries, or paragraphs when it has none."""
    out = []
    if inline:
        out.append(line_start(roff_inline(inline)))
    col = entry_column(lines)
    entries, plain = [], []
    for line in lines:
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        stripped = line.strip()
        if col is not None and indent < col - 1 and (indent == 2 or stripped.startswith('-')):
            if len(line) > col and line[col - 1] == ' ' and line[:col].strip():
                entries.append([line[:col].strip(), line[col:].strip()])
            else:
                parts = re.split(r'\s{2,}', line.strip(), maxsplit=1)
                entries.append([parts[0], parts[1] if len(parts) > 1 else ''])
        elif indent > 2 and entries:
            entries[-1][1] = (entries[-1][1] + ' ' + line.strip()).strip()
        elif indent == 0 and inline and not entries:
            out.append(line_start(roff_inline(line.strip())))
        else:
            plain.append(line.strip())
    for term, text in entries:
        out += ['.TP', line_start('\\fB' + roff_text(term) + '\\fR'), line_start(roff_inline(text))]
    if plain:
        out.append('.PP')
        out += [line_start(roff_inline(p)) for p in plain]
    return out


def include_sections(path):
    """{SECTION: [roff lines]} of the include file, in order."""
    sections, name, buf, fence = {}, None, [], False
    with open(path, encoding='utf-8') as f:
        for raw in f:
            line = raw.rstrip('\n')
            if line.startswith('```'):
                fence = not fence
                buf.append('.PP' if fence else '.fi')
                if fence:
                    buf += ['.nf', '.RS 4']
                else:
                    buf[-1:] = ['.RE', '.fi']
                continue
            if fence:
                buf.append(line_start(roff_text(line)))
                continue
            if line.startswith('## '):
                name = line[3:].strip().upper()
                buf = sections.setdefault(name, [])
                continue
            if name is None:
                continue  # the file's title and notes before the first section
            if not line.strip():
                buf.append('.PP')
            else:
                buf.append(line_start(roff_inline(line.strip())))
    return sections


def summaries(exe):
    """{command: one-line summary} from strapsim --help."""
    _, _, blocks = parse_help(run_help(exe, 'strapsim'))
    out = {}
    for name, _, lines in blocks:
        if name == 'commands':
            for line in lines:
                m = re.match(r'^  ([a-z]+)\s+(.*)$', line)
                if m:
                    out[m.group(1)] = m.group(2)
    return out


def page(exe, cmd, include, version):
    help_text = run_help(exe, cmd)
    usage, desc, blocks = parse_help(help_text)
    if not usage:  # strapsim --help: a title line, then "usage: ..." as a block
        for b in [b for b in blocks if b[0] == 'usage']:
            usage = [b[1]]
            blocks.remove(b)
    title = 'strapsim' if cmd == 'strapsim' else 'strapsim-' + cmd
    summary = ('strap-down inertial navigation error simulator' if cmd == 'strapsim'
               else summaries(exe).get(cmd, cmd))
    extra = include_sections(include)
    out = ['.\\" Generated by doc/man/mkman.py from `%s --help` and doc/man/%s.md: edit those.'
           % ('strapsim' if cmd == 'strapsim' else 'strapsim ' + cmd, title),
           '.TH %s 1 "" "strapsim %s" "strapsim manual"' % (title.upper(), version),
           '.SH NAME', '%s \\- %s' % (roff_text(title), roff_text(summary)),
           '.SH SYNOPSIS', '.nf']
    out += [line_start(roff_text(u)) for u in usage] if usage else ['strapsim']
    out += ['.fi', '.SH DESCRIPTION'] + description_roff(desc)
    out += extra.pop('DESCRIPTION', [])
    for name, inline, lines in blocks:
        out.append('.SH ' + roff_text(name.upper()))
        out += block_roff(inline, lines)
    for name, lines in extra.items():
        out.append('.SH ' + roff_text(name))
        out += lines
    return '\n'.join(out) + '\n'


def main():
    if len(sys.argv) != 6:
        sys.stderr.write('usage: mkman.py STRAPSIM COMMAND INCLUDE.md OUT.1 VERSION\n')
        return 2
    exe, cmd, include, out_path, version = sys.argv[1:]
    text = page(exe, cmd, include, version)
    with open(out_path, 'w', encoding='utf-8') as f:
        f.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
