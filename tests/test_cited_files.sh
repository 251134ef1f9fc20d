#!/bin/sh
# test_cited_files.sh - every repository file the code and the docs cite
# exists (a clone sees only what is committed: a citation of a file kept
# elsewhere, such as the first design notes, points nowhere).
#
#   sh tests/test_cited_files.sh SOURCE_ROOT      check the tree at SOURCE_ROOT
#   sh tests/test_cited_files.sh --self-test      check that the check can fail
#
# Scanned: the .c, .h, .cpp, .md, .sh and meson.build files of the tree (the
# files git tracks when SOURCE_ROOT is a git work tree, else every such file
# outside build*/ and .git/). A citation is
#   - a repository path: a word that starts with a top-level folder (ins/,
#     trajectories/, montecarlo/, scenarios/, tests/, doc/ or any other
#     folder of the tree) and ends in a file name with an extension
#     ("ins/LINEAR.md", "montecarlo/cli/cmd_run.c"), or in "/" (a folder);
#     resolved against SOURCE_ROOT;
#   - in a .md file, a Markdown link or image "](target)" that is not a URL;
#     resolved against the citing file's folder; its "#anchor" part (or a
#     link "#anchor" within the file) must be a heading of the target .md
#     file, as GitHub makes anchors: lower case, punctuation other than - and
#     _ dropped, spaces to hyphens, -1, -2 for a repeated heading.
# Not citations: bare file names without a folder ("mc_run.c", "DESIGN.md":
# they name a sibling, or nothing; write "doc/DESIGN.md"), paths inside
# another path ("build/tests/x", "../trajectories/x.csv" in a scene), words
# with a wildcard ("tests/bad/traj_*.csv") or a placeholder component in
# capitals without an extension ("tests/golden/NAME/", "tests/bad/FILE"), and
# words without an extension ("tests/test_maneuver", an executable).
# A file counts as existing when it is in the scanned tree's file list
# (tracked by git, when git is there), or is a folder of one.
#
# Prints "FILE:LINE: cites PATH, which does not exist" for each missing one,
# then "N citations checked, M missing"; exit status 1 when M > 0 (or when
# nothing was checked: a scan that finds no citation is broken).
set -u

# list_files ROOT: every file of the tree, relative to ROOT, one per line
list_files() {
    if git -C "$1" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
        git -C "$1" ls-files
    else
        (cd "$1" && find . \( -name '.git' -o -name 'build*' \) -prune -o -type f -print |
            sed 's#^\./##')
    fi
}

# check ROOT: the check proper (see the file header)
check() {
    root=$1
    all=$(mktemp "${TMPDIR:-/tmp}/strapsim-cited.XXXXXX") || exit 1
    list_files "$root" >"$all"
    # the scanned files that exist (git also lists a file deleted but not staged)
    grep -E '\.(c|h|cpp|md|sh)$|(^|/)meson\.build$' "$all" | while IFS= read -r f; do
        [ -f "$root/$f" ] && printf '%s\n' "$f"
    done >"$all.scan"
    (cd "$root" && awk -v listfile="$all" -v scanfile="$all.scan" '
        # normalise a/./b/../c to a/c; "" when it climbs above the root
        function norm(p,    n, i, k, part, out) {
            n = split(p, part, "/")
            k = 0
            for (i = 1; i <= n; i++) {
                if (part[i] == "" || part[i] == ".") continue
                if (part[i] == "..") { if (k == 0) return ""; k--; continue }
                out[++k] = part[i]
            }
            p = ""
            for (i = 1; i <= k; i++) p = p (i > 1 ? "/" : "") out[i]
            return p
        }
        function dir_of(f) { return f ~ /\// ? substr(f, 1, match(f, /\/[^\/]*$/) - 1) : "" }
        function missing(path, shown) {
            checked++
            if (!(path in exists)) {
                printf "%s:%d: cites %s, which does not exist\n", FILENAME, FNR, shown
                bad++
            }
        }
        # a repository path: skip wildcards, placeholders, words without extension
        function repo_path(tok,    n, i, part, is_dir) {
            sub(/\.+$/, "", tok)
            if (tok ~ /\*/) return
            is_dir = tok ~ /\/$/
            n = split(tok, part, "/")
            for (i = 1; i <= n; i++) if (part[i] ~ /^[A-Z][A-Z0-9_]*$/) return
            if (!is_dir && part[n] !~ /[^.]\.[A-Za-z0-9]+$/) return
            missing(norm(tok), tok)
        }
        function md_link(tok, file,    anchor, target) {
            if (tok ~ /^[A-Za-z][A-Za-z0-9+.-]*:/) return
            anchor = ""
            if (tok ~ /#/) {
                anchor = substr(tok, index(tok, "#") + 1)
                sub(/#.*/, "", tok)
            }
            if (tok == "") target = file
            else if (tok ~ /^\//) target = norm(tok)
            else target = norm(dir_of(file) "/" tok)
            if (tok != "") missing(target, tok)
            if (anchor != "" && target ~ /\.md$/) {
                # checked in END, when every file'"'"'s headings are known
                n_anchor++
                a_target[n_anchor] = target
                a_name[n_anchor] = anchor
                a_where[n_anchor] = FILENAME ":" FNR
                a_shown[n_anchor] = (tok == "" ? "" : tok) "#" anchor
            }
        }
        # GitHub'"'"'s anchor of a heading: lower case, ASCII punctuation but - and _
        # dropped, spaces to hyphens; a repeated one gets -1, -2, ...
        function slug(h,    s) {
            s = tolower(h)
            gsub(punct, "", s)
            gsub(/ /, "-", s)
            return s
        }
        BEGIN {
            while ((getline line < scanfile) > 0) ARGV[ARGC++] = line
            while ((getline line < listfile) > 0) {
                exists[line] = 1
                d = line
                while (d ~ /\//) {
                    d = dir_of(d)
                    exists[d] = 1
                    top[d ~ /\// ? "" : d] = 1
                }
            }
            split("ins trajectories montecarlo scenarios tests doc", fixed, " ")
            for (i in fixed) top[fixed[i]] = 1
            alt = ""
            for (d in top) if (d != "") alt = alt (alt == "" ? "" : "|") d
            gsub(/\./, "\\.", alt)
            path_re = "(^|[^A-Za-z0-9_./-])(" alt ")/[A-Za-z0-9_./+*-]*"
            punct = "[][!\"#$%&\047()*+,./:;<=>?@\\\\^`{|}~]"
        }
        {
            s = $0
            while (match(s, path_re)) {
                tok = substr(s, RSTART, RLENGTH)
                if (substr(tok, 1, 1) !~ /[A-Za-z]/ || RSTART > 1) tok = substr(tok, 2)
                s = substr(s, RSTART + RLENGTH)
                repo_path(tok)
            }
            if (FILENAME ~ /\.md$/) {
                if (FNR == 1) fence = 0
                if ($0 ~ /^(```|~~~)/) fence = !fence
                if (!fence && $0 ~ /^#+ /) {
                    h = $0
                    sub(/^#+ +/, "", h)
                    sub(/ +#* *$/, "", h)
                    a = slug(h)
                    if ((FILENAME "#" a) in heading) a = a "-" (++dup[FILENAME "#" a])
                    heading[FILENAME "#" a] = 1
                }
                s = $0
                while (match(s, /\]\([^) ]+/)) {
                    tok = substr(s, RSTART + 2, RLENGTH - 2)
                    s = substr(s, RSTART + RLENGTH)
                    gsub(/^<|>$/, "", tok)
                    md_link(tok, FILENAME)
                }
            }
        }
        END {
            for (i = 1; i <= n_anchor; i++) {
                checked++
                if (!((a_target[i] "#" a_name[i]) in heading)) {
                    printf "%s: cites %s, a heading that does not exist\n", a_where[i], a_shown[i]
                    bad++
                }
            }
            printf "%d citations checked, %d missing\n", checked, bad
            exit (bad > 0 || checked == 0) ? 1 : 0
        }' </dev/null)
    st=$?
    rm -f "$all" "$all.scan"
    return $st
}

# self_test: a small tree without git, one citation of each kind present and
# missing; the check must fail and name exactly the missing ones
self_test() {
    t=$(mktemp -d "${TMPDIR:-/tmp}/strapsim-cited-self.XXXXXX") || exit 1
    # folder names in variables, so that this file itself cites nothing missing
    i=ins
    d=doc
    mkdir -p "$t/$i" "$t/$d" "$t/tests"
    printf 'x\n' >"$t/$i/NOTE.md"
    printf '/* derivation: %s/NOTE.md, see %s/GONE.md and tests/bad/FILE */\n' $i $d >"$t/$i/a.c"
    printf '# d\n\nSee [n](../%s/NOTE.md), [g](../%s/GONE.md), [w](https://x.org/a.md),\n' $i $i \
        >"$t/$d/D.md"
    printf '[a](#anchor) and %s/ and tests/*.sh and %s/ins_x.c.\n' $i $i >>"$t/$d/D.md"
    printf '[b](#d) and [c](../%s/NOTE.md#x).\n' $i >>"$t/$d/D.md"
    out=$(check "$t" | LC_ALL=C sort)
    st=$(check "$t" >/dev/null; echo $?)
    rm -rf "$t"
    expect="10 citations checked, 5 missing
$d/D.md:3: cites ../$i/GONE.md, which does not exist
$d/D.md:4: cites #anchor, a heading that does not exist
$d/D.md:4: cites $i/ins_x.c, which does not exist
$d/D.md:5: cites ../$i/NOTE.md#x, a heading that does not exist
$i/a.c:1: cites $d/GONE.md, which does not exist"
    if [ "$st" -eq 1 ] && [ "$out" = "$expect" ]; then
        echo "ok: the check names every missing citation and fails"
        return 0
    fi
    echo "FAIL: the check on a planted tree gave status $st and:"
    printf '%s\n' "$out"
    echo "expected status 1 and:"
    printf '%s\n' "$expect"
    return 1
}

if [ $# -ne 1 ]; then
    echo "usage: sh $0 SOURCE_ROOT | --self-test" >&2
    exit 2
fi
if [ "$1" = "--self-test" ]; then
    self_test
else
    check "$1"
fi
