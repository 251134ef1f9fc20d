#!/bin/sh
# tests/test_options.sh STRAPSIM - one meaning per option letter, and usage
# errors that name the option.
#
# The known answer for the letters: every "-X, --long" pair in the --help of
# every command (the help is what a user reads; the option tables must match
# it, which tests/test_cli.sh's cases exercise). A letter bound to two long
# names in two commands fails. The usage errors: each command given an
# unknown long option, an unknown letter and a value-taking option without
# its value names exactly that option and exits 2.
. "$(dirname "$0")/lib.sh"
t_args 1 "STRAPSIM" "$@"
S=$(t_abs "$1")
t_tmpdir options
cmds=$("$S" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }')
if [ "$(echo "$cmds" | wc -w)" -ge 10 ]; then
    ok "command list read from strapsim --help"
else
    not_ok "command list read from strapsim --help" "got: $cmds"
fi
for c in $cmds; do
    "$S" "$c" --help | sed -n 's/^ *-\([A-Za-z]\), --\([a-z][a-z-]*\).*/\1 \2/p' |
        sed "s/\$/ $c/" >>"$tmp/letters"
done
clash=$(sort -u -k1,2 "$tmp/letters" | awk '{ if (($1 in seen) && seen[$1] != $2) print $1 ": --" seen[$1] " (" who[$1] ") and --" $2 " (" $3 ")"; seen[$1] = $2; who[$1] = $3 }')
if [ -s "$tmp/letters" ] && [ -z "$clash" ]; then
    ok "one meaning per letter ($(cut -d' ' -f1 "$tmp/letters" | sort -u | tr -d '\n'))"
else
    not_ok "one meaning per letter" "$clash"
fi
# usage_names CMD ARG EXPECTED: strapsim CMD ARG exits 2 and says EXPECTED.
usage_names() {
    "$S" "$1" "$2" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && grep -qF -- "$3" "$tmp/err"; then
        ok "$1 $2: $3"
    else
        not_ok "$1 $2" "exit $rc: $(head -1 "$tmp/err") (expected: $3)"
    fi
}
for c in $cmds; do
    [ "$c" = plot ] && continue # plot reads its own arguments (a directory)
    usage_names "$c" --no-such-option "unknown option '--no-such-option'"
    usage_names "$c" -Z "unknown option '-Z'"
done
usage_names run --output "option '--output' is missing its value"
usage_names run -o "option '-o' is missing its value"
usage_names allan -n "unknown option '-n'" # -n is --iterations elsewhere; allan has none
t_done
