#!/bin/sh
# test_install.sh - `meson install` into a temporary DESTDIR, then use the
# installed files as a user would, from another directory:
#   - the files: strapsim, libstrapsim (shared and static), strapsim.h,
#     strapsim.pc, the man pages, the Python module, share/strapsim/;
#   - every shipped scene's trajectory is installed (when the source has it);
#   - the installed strapsim runs its default scene from share/strapsim/
#     (STRAPSIM_DATA_DIR points it there: a DESTDIR is not the prefix it was
#     built for; the .deb test of .ci/run checks the built-in path);
#   - examples/c builds with pkg-config against the install and runs;
#   - the Python blocks of doc/python.md and README.md run against the installed module.
#
#   sh tests/test_install.sh BUILD SOURCE PREFIX LIBDIR PYTHON_DIR PYTHON
set -u
build=$1 src=$2 prefix=$3 libdir=$4 pydir=$5 python=$6
t=$(mktemp -d "${TMPDIR:-/tmp}/strapsim-install.XXXXXX") || exit 1
trap 'rm -rf "$t"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }

meson install -C "$build" --no-rebuild --quiet --destdir "$t/root" >"$t/install.log" 2>&1 ||
    { cat "$t/install.log"; bad "meson install"; exit 1; }
root=$t/root$prefix
case $libdir in /*) lib=$t/root$libdir ;; *) lib=$root/$libdir ;; esac
case $pydir in /*) py=$t/root$pydir ;; *) py=$root/$pydir ;; esac
py=${py%/}
data=$root/share/strapsim
for f in "$root/bin/strapsim" "$lib/libstrapsim.so.0" "$lib/libstrapsim.a" \
    "$root/include/strapsim.h" "$lib/pkgconfig/strapsim.pc" "$root/share/man/man1/strapsim.1" \
    "$root/share/man/man1/strapsim-run.1" "$py/strapsim/__init__.py" \
    "$data/scenarios/aggressive_in_lane_stop.yaml" "$data/scenarios/imu/bosch_bmi088.yaml"; do
    [ -f "$f" ] || bad "not installed: ${f#"$t/root"}"
done
[ "$fail" -eq 0 ] && ok "the installed files are there"

# every scene's trajectory: installed exactly when the source tree has it
missing=0
for s in "$data"/scenarios/*.yaml "$data"/scenarios/stress/*.yaml; do
    tr=$(sed -n 's/^trajectory: *//p' "$s")
    [ -n "$tr" ] || continue
    d=$(dirname "$s")
    rel=${d#"$data/"}
    if [ -f "$src/$rel/$tr" ] && [ ! -f "$d/$tr" ]; then
        bad "${s#"$data/"}: its trajectory $tr is not installed"
        missing=1
    fi
done
[ "$missing" -eq 0 ] && ok "every shipped scene's trajectory is installed"

mkdir "$t/elsewhere"
cd "$t/elsewhere" || exit 1
if LD_LIBRARY_PATH=$lib STRAPSIM_DATA_DIR=$data "$root/bin/strapsim" run -n 20 -t 2 -q \
    -o out >run.txt 2>&1 && grep -q "$data/scenarios/aggressive_in_lane_stop.yaml" out/run.json; then
    ok "the installed strapsim runs its default scene from share/strapsim ($(head -n1 run.txt))"
else
    cat run.txt
    bad "the installed strapsim and its default scene"
fi
# the build tree's strapsim, from the same other directory: the source tree's scenes
if env -u STRAPSIM_DATA_DIR "$build/montecarlo/strapsim" run -n 20 -q -o out-build >run.txt 2>&1 &&
    grep -q "$src/scenarios/aggressive_in_lane_stop.yaml" out-build/run.json; then
    ok "the build tree's strapsim runs the source tree's default scene from another directory"
else
    cat run.txt
    bad "the build tree's strapsim and its default scene"
fi
# a data folder without the scene: the error names the path looked up, exit 2
STRAPSIM_DATA_DIR=$t/none "$root/bin/strapsim" run -n 20 -q -o out-none >none.txt 2>&1
st=$?
if [ "$st" -eq 2 ] && grep -q "$t/none/scenarios/aggressive_in_lane_stop.yaml" none.txt &&
    [ ! -e out-none ]; then
    ok "STRAPSIM_DATA_DIR without scenes: exit 2, the path in the message, nothing written"
else
    cat none.txt
    bad "STRAPSIM_DATA_DIR without scenes (exit $st)"
fi
if LD_LIBRARY_PATH=$lib man --warnings -l "$root/share/man/man1/strapsim-run.1" >man.txt 2>&1 &&
    grep -q -- "--iterations" man.txt; then
    ok "man -l renders strapsim-run(1)"
elif ! command -v man >/dev/null 2>&1; then
    ok "man -l: man is not installed, skipped"
else
    bad "man -l strapsim-run.1"
fi

# the C example, outside the tree, through pkg-config
cp "$src/examples/c/run_scene.c" "$src/examples/c/Makefile" .
if PKG_CONFIG_PATH=$lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$t/root make -s >make.txt 2>&1 &&
    LD_LIBRARY_PATH=$lib STRAPSIM_DATA_DIR=$data ./run_scene "" 20 >c.txt 2>&1; then
    bad "run_scene with an empty scene path must fail"
elif grep -q "run_scene: error: " c.txt &&
    LD_LIBRARY_PATH=$lib STRAPSIM_DATA_DIR=$data ./run_scene >c.txt 2>&1 &&
    grep -q "cross  *1 sigma" c.txt; then
    ok "examples/c builds with pkg-config and runs: $(sed -n 's/^  cross  *//p' c.txt)"
else
    cat make.txt c.txt
    bad "examples/c against the install"
fi

# the same example linked statically (cc -static with pkg-config --static):
# each archive comes before the libraries it needs (GeographicLib before the
# C++ runtime and libm, which its own geographiclib.pc does not name)
pc() { PKG_CONFIG_PATH=$lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$t/root pkg-config "$@"; }
# shellcheck disable=SC2046 # pkg-config's flags are words
if ${CC:-cc} -static -std=c17 $(pc --cflags strapsim) -o run_static run_scene.c \
    $(pc --static --libs strapsim) >static.txt 2>&1 &&
    STRAPSIM_DATA_DIR=$data ./run_static >cs.txt 2>&1 && grep -q "cross  *1 sigma" cs.txt; then
    ok "examples/c links with cc -static and pkg-config --static, and runs"
else
    grep -v 'statically linked applications' static.txt cs.txt 2>/dev/null | tail -n 20
    bad "examples/c linked with cc -static and pkg-config --static"
fi

# the Python block of the docs, against the installed module and library
export LD_LIBRARY_PATH="$lib" PYTHONPATH="$py" STRAPSIM_DATA_DIR="$data"
unset STRAPSIM_LIB
where=$("$python" -c 'import strapsim; print(strapsim.__file__)' 2>&1)
"$python" "$src/tests/test_python.py" --snippet-only "$src" >py.txt 2>&1
st=$?
if [ "$where" = "$py/strapsim/__init__.py" ] && [ "$st" -eq 0 ] && ! grep -q "^FAIL" py.txt; then
    ok "the Python blocks of doc/python.md and README.md run against the install"
else
    echo "$where"
    cat py.txt
    bad "the Python block against the install"
fi
[ "$fail" -eq 0 ] && echo "install: all checks passed"
exit "$fail"
