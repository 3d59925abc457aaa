#!/bin/sh
# vcan smoke test: the kernel SocketCAN path works end to end with can-utils.
# Usage: vcan_smoke_test.sh [IFACE]   (default vcan0)
#
# Starts `candump -n 1` on IFACE, sends 123#DEADBEEF with cansend (repeating
# until candump has its frame, so there is no timing assumption about when
# candump is ready), and checks that candump printed exactly that ID,
# length and data. Fails with a message naming what is missing.
set -u
iface=${1:-vcan0}

for t in candump cansend ip; do
  command -v "$t" >/dev/null 2>&1 || { echo "FAIL: '$t' not found (run tools/install-deps)"; exit 1; }
done
if ! ip link show dev "$iface" >/dev/null 2>&1; then
  echo "FAIL: interface $iface does not exist: create it with 'sudo tools/vcan-up $iface'" \
       "or run the test through 'tools/vcan-vm --ifaces $iface -- ...'"
  exit 1
fi

out=$(mktemp "${TMPDIR:-/tmp}/vcan_smoke.XXXXXX")
trap 'rm -f "$out"' EXIT
# -T: candump gives up after 60 s without traffic, so a broken bus cannot hang the test.
candump -n 1 -T 60000 "$iface" > "$out" 2>&1 &
dump=$!
tries=0
while kill -0 "$dump" 2>/dev/null && [ "$tries" -lt 300 ]; do
  cansend "$iface" 123#DEADBEEF || { echo "FAIL: cansend $iface 123#DEADBEEF failed"; kill "$dump"; exit 1; }
  tries=$((tries + 1))
  sleep 0.2
done
kill "$dump" 2>/dev/null
wait "$dump" 2>/dev/null

got=$(tr -s ' ' < "$out" | sed 's/^ //')
want="$iface 123 [4] DE AD BE EF"
if [ "$got" = "$want" ]; then
  echo "PASS: candump on $iface saw '$want' after $tries send(s)"
  exit 0
fi
echo "FAIL: expected candump line '$want', got '$got'"
exit 1
