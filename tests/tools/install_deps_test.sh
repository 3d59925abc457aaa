#!/bin/sh
# tools/install-deps against a fake dpkg-query / apt-get / sudo on PATH:
#  1. everything installed: exit 0 quickly, apt-get never called;
#  2. two packages missing: apt-get update, then apt-get install with
#     exactly those two packages (fake apt-get records its argv).
# Usage: install_deps_test.sh PATH/TO/tools/install-deps
set -u
script=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/install_deps_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

mkdir "$work/bin"
# dpkg-query -W -f=FORMAT PACKAGE: "installed" unless PACKAGE is listed in
# $work/missing (one name a line).
cat > "$work/bin/dpkg-query" <<FAKE
#!/bin/sh
for last; do :; done
if grep -qx -- "\$last" "$work/missing" 2>/dev/null; then printf 'not-installed'; else printf 'installed'; fi
FAKE
# apt-get: one line per call, the arguments separated by '|'.
cat > "$work/bin/apt-get" <<FAKE
#!/bin/sh
(IFS='|'; printf '%s\n' "\$*") >> "$work/apt-get.log"
FAKE
# sudo (when the test runs as another user): run the command, recorded.
cat > "$work/bin/sudo" <<FAKE
#!/bin/sh
echo sudo >> "$work/sudo.log"
exec "\$@"
FAKE
chmod +x "$work/bin/dpkg-query" "$work/bin/apt-get" "$work/bin/sudo"
PATH="$work/bin:$PATH"
export PATH

# --- 1. nothing missing -------------------------------------------------------
: > "$work/missing"
start=$(date +%s)
out=$("$script" 2>&1) || fail "exit status $? with every package installed: $out"
elapsed=$(( $(date +%s) - start ))
[ ! -e "$work/apt-get.log" ] || fail "apt-get was called with everything installed: $(cat "$work/apt-get.log")"
[ "$elapsed" -le 5 ] || fail "took ${elapsed} s with everything installed"
case $out in *"packages present"*) ;; *) fail "no 'packages present' line: $out" ;; esac
echo "ok: everything installed -> exit 0 in ${elapsed} s, no apt-get"

# --- 2. two packages missing --------------------------------------------------
"$script" --list | grep -qx can-utils || fail "can-utils is not in --list"
"$script" --list | grep -qx libode-dev || fail "libode-dev is not in --list"
printf 'can-utils\nlibode-dev\n' > "$work/missing"
out=$("$script" 2>&1) || fail "exit status $? when installing: $out"
[ -e "$work/apt-get.log" ] || fail "apt-get was not called: $out"
install=$(grep '^install|' "$work/apt-get.log") || fail "no apt-get install: $(cat "$work/apt-get.log")"
[ "$(grep -c '^install|' "$work/apt-get.log")" -eq 1 ] || fail "apt-get install called more than once"
grep -qx 'update|-qq' "$work/apt-get.log" || fail "no apt-get update before install: $(cat "$work/apt-get.log")"
[ "$(head -1 "$work/apt-get.log")" = 'update|-qq' ] || fail "apt-get update is not first"
# The package arguments are the words after the options.
pkgs=$(printf '%s\n' "$install" | tr '|' '\n' | grep -v '^-' | grep -vx install | sort | tr '\n' ' ')
[ "$pkgs" = "can-utils libode-dev " ] || fail "apt-get install got '$pkgs', want exactly 'can-utils libode-dev '"
echo "ok: missing can-utils libode-dev -> apt-get install $pkgs"
echo PASS
