#!/usr/bin/python3
"""Writes the seed corpus of pipeline_fuzz (corpus/pipeline/): byte streams in
the harness's format (see pipeline_fuzz.cpp), a few KB each. Run from
tests/fuzz when the format changes: /usr/bin/python3 make_pipeline_seeds.py"""
import random
import struct


def config(estimator, scheme, pair=False, transponder=True, wgs84=False, fixed=False,
           period=2, min_pairs=1, pairs=0, distributed=False, noise=False):
    a = estimator | ((scheme - 1) << 2) | (pair << 4) | (transponder << 5) | (wgs84 << 6) | (fixed << 7)
    b = period | (min_pairs << 2) | (pairs << 4) | (distributed << 6) | (noise << 7)
    return bytes([a, b])


def sim_plot(rng, k, radar, dt, no_id=False, no_modec=False):
    tag = rng.choice([0, 1, 2]) | ((k | (no_id << 3) | (no_modec << 4)) << 3)
    return bytes([tag, radar, dt]) + struct.pack('bb', rng.randint(-20, 20), rng.randint(-20, 20))


def track(rng, k):
    return bytes([4 | (k << 3), 0]) + struct.pack('bbb', rng.randint(-5, 5), rng.randint(-9, 9), rng.randint(-9, 9))


def traffic(rng, n, fixed=False):
    out = b''
    for i in range(n):
        k = rng.randrange(8 if fixed else 7)
        out += sim_plot(rng, k, rng.randrange(3), rng.randint(0, 12))
        if i % 25 == 0:
            out += track(rng, rng.randrange(7))
    return out


def raw_plot(rng):
    how = rng.randrange(256)
    b = bytes([3 | (rng.randrange(32) << 3), how]) + struct.pack('b', rng.randint(-4, 4))
    for shift, size in ((0, 2), (2, 2), (4, 2), (6, 2)):
        b += bytes(rng.randrange(256) for _ in range(size))
        mode = (how >> shift) & 3
        b += bytes(rng.randrange(256) for _ in range({0: 0, 1: 1, 2: 8, 3: 1}[mode]))
    return b


rng = random.Random(9)
seeds = {
    'flat_mse_scheme4': config(1, 4) + traffic(rng, 500),
    'wgs84_fixed_transponder': config(1, 4, wgs84=True, fixed=True) + traffic(rng, 400, fixed=True),
    'ekf_scheme3_pair': config(2, 3, pair=True, period=1, min_pairs=0) + traffic(rng, 400),
    'lse_scheme1_no_transponder': config(0, 1, transponder=False, pairs=2, noise=True) + traffic(rng, 300),
    'distributed_fixed': config(1, 2, fixed=True, distributed=True) + traffic(rng, 300, fixed=True),
}
# Faults in a clean stream: raw values, clock jumps, duplicates, manoeuvres.
faults = config(1, 4) + traffic(rng, 150)
for i in range(40):
    faults += raw_plot(rng)
    faults += traffic(rng, 5)
faults += bytes([6 | (0 << 3)]) + struct.pack('h', 3000) + traffic(rng, 50)
faults += bytes([6 | (1 << 3), 0]) + traffic(rng, 20)  # the feed on a NaN clock
faults += bytes([6 | (3 << 3)]) + struct.pack('b', 1) + traffic(rng, 50)
faults += bytes([7, 7, 5 | (2 << 3), 40, 216]) + traffic(rng, 50)
seeds['faults'] = faults
for name, data in seeds.items():
    with open('corpus/pipeline/%s.bin' % name, 'wb') as f:
        f.write(data)
    print(name, len(data))
