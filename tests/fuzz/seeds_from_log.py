#!/usr/bin/env python3
"""Turn a recorded bus.log (candump -l) into a seed input of the frame-based
fuzz targets (tests/fuzz/fuzz_bus.hpp's encoding: 5 header bytes + payload).

Each frame keeps its ID (function code, node literal), length and bytes; the
time step byte is the gap to the previous frame in units of 100 us (at most
255). A seed made from a run's bring-up holds the real SDO, NMT, boot-up and
PDO traffic, so the fuzzer starts from inputs that reach deep into the
handlers.

usage: seeds_from_log.py BUS_LOG OUT_FILE [--first N] [--skip K]
"""
import argparse
import re
import sys

LINE = re.compile(r'^\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]{3,8})#(#?)([0-9A-Fa-f]?)([0-9A-Fa-fR.]*)\s*$')
FD_DLC = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]


def encode(line, last_t):
    m = LINE.match(line)
    if not m:
        return None, last_t
    t = float(m.group(1))
    ident = int(m.group(2), 16)
    fd = m.group(3) == '#'
    flags_nibble = m.group(4)
    rest = m.group(5)
    extended = len(m.group(2)) == 8
    rtr = False
    if fd:
        data = bytes.fromhex(rest.replace('.', ''))
        b0 = 0x1 | (0x8 if flags_nibble and int(flags_nibble, 16) & 1 else 0)
        b3 = FD_DLC.index(len(data))
    else:
        text = flags_nibble + rest
        if text.startswith('R'):
            rtr, data = True, b''
        else:
            data = bytes.fromhex(text.replace('.', ''))
        b0 = 0x2 if rtr else 0
        b3 = len(data)
    if extended:
        b0 |= 0x4
    step = 0 if last_t is None else min(255, int(round((t - last_t) * 1e4)))
    header = bytes([b0, (ident >> 7) & 0x0F, ident & 0x7F, b3, step])
    return header + data, t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('log')
    ap.add_argument('out')
    ap.add_argument('--first', type=int, default=400, help='frames to take (default 400)')
    ap.add_argument('--skip', type=int, default=0, help='frames to skip first (default 0)')
    a = ap.parse_args()
    out, last_t, n, seen = bytearray(), None, 0, 0
    with open(a.log) as f:
        for line in f:
            enc, t = encode(line, last_t)
            if enc is None:
                continue
            seen += 1
            if seen <= a.skip:
                last_t = t
                continue
            out += enc
            last_t = t
            n += 1
            if n >= a.first:
                break
    if n == 0:
        sys.exit(f'seeds_from_log.py: no frame lines in {a.log}')
    with open(a.out, 'wb') as f:
        f.write(out)
    print(f'{a.out}: {n} frames, {len(out)} bytes')


if __name__ == '__main__':
    main()
