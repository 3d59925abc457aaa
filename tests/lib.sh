# Shared preamble of the shell tests (POSIX sh), sourced after `src=$2`:
#   . "$src/tests/lib.sh"; make_work NAME
# fail MESSAGE   prints "FAIL: MESSAGE" and exits 1;
# make_work NAME makes $work, a fresh folder under $TMPDIR (or /tmp) named
#                after NAME, removed when the test exits.
fail() { echo "FAIL: $*"; exit 1; }
make_work() {
  work=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX") || fail "cannot make a temporary folder"
  trap 'rm -rf "$work"' EXIT
}
