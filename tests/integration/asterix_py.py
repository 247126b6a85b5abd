"""Minimal ASTERIX reading for the tests: data blocks, and the CAT048 / CAT063
records ssrbias writes, split into items by FRN (an independent reading of
the specs, not the C++ decoder). Items of other lengths than those below
(compound CAT048 items) are refused loudly rather than guessed."""
import struct

RHO_LSB = 1852.0 / 256.0
ANGLE_LSB = 360.0 / 65536.0


def blocks(data):
    """[(category, payload)] of raw concatenated data blocks."""
    out, i = [], 0
    while i < len(data):
        if i + 3 > len(data):
            raise ValueError("block header cut at byte %d" % i)
        cat, n = data[i], struct.unpack(">H", data[i + 1:i + 3])[0]
        if n < 3 or i + n > len(data):
            raise ValueError("bad LEN %d at byte %d" % (n, i))
        out.append((cat, data[i + 3:i + n]))
        i += n
    return out


def _ext(b, i):
    j = i
    while b[j] & 1:
        j += 1
    return j + 1 - i


def _rep(size):
    return lambda b, i: 1 + b[i] * size


def _explicit(b, i):
    return b[i]


def _fixed(n):
    return lambda b, i: n


CAT048 = {1: _fixed(2), 2: _fixed(3), 3: _ext, 4: _fixed(4), 5: _fixed(2), 6: _fixed(2), 8: _fixed(3),
          9: _fixed(6), 10: _rep(8), 11: _fixed(2), 12: _fixed(4), 13: _fixed(4), 14: _ext, 15: _fixed(4),
          16: _ext, 17: _fixed(2), 19: _fixed(2), 21: _fixed(2), 22: _fixed(7), 23: _fixed(1), 24: _fixed(2),
          25: _fixed(1), 27: _explicit, 28: _explicit}
CAT063 = {1: _fixed(2), 2: _fixed(1), 3: _fixed(3), 4: _fixed(2), 5: _ext, 6: _fixed(2), 7: _fixed(4),
          8: _fixed(2), 9: _fixed(4), 10: _fixed(2), 11: _fixed(2), 13: _explicit, 14: _explicit}


def records(payload, uap):
    """[(record bytes, {frn: item bytes})] of one block's records."""
    out, i = [], 0
    while i < len(payload):
        start = i
        frns, octet = [], 0
        while True:
            b = payload[i]
            for bit in range(7):
                if b & (0x80 >> bit):
                    frns.append(octet * 7 + bit + 1)
            i += 1
            octet += 1
            if not b & 1:
                break
        items = {}
        for f in frns:
            if f not in uap:
                raise ValueError("FRN %d: not read by this test helper" % f)
            n = uap[f](payload, i)
            items[f] = payload[i:i + n]
            i += n
        out.append((bytes(payload[start:i]), items))
    return out


def all_records(data, cat, uap):
    return [r for c, p in blocks(data) if c == cat for r in records(p, uap)]


def signed16(b):
    return struct.unpack(">h", b)[0]


def i063(items):
    """CAT063 values: sensor (sac, sic), time of day, SRG, SRB (m), azimuth bias (deg)."""
    v = {"sensor": tuple(items[4]), "tod": int.from_bytes(items[3], "big") / 128.0}
    if 7 in items:
        v["range_gain"] = signed16(items[7][0:2]) * 1e-5
        v["range_bias_m"] = signed16(items[7][2:4]) * 1852.0 / 128.0
    if 8 in items:
        v["azimuth_bias_deg"] = signed16(items[8]) * ANGLE_LSB
    return v


def i048_position(items):
    rho, theta = struct.unpack(">HH", items[4])
    return rho * RHO_LSB, theta * ANGLE_LSB
