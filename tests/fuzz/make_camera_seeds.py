#!/usr/bin/env python3
"""Writes tests/fuzz/seeds/camera/*.bin, the seeds of fuzz_camera: valid
cameras of each aperture and FOV model.  tests/fuzz/fuzz_camera.c reads a
float field as a selector byte (0: raw) and 8 little-endian bytes, an int
field as a selector byte (1: raw) and 4 bytes, the rest as single bytes."""
import struct

def d(v): return b"\x00" + struct.pack("<d", v)
def i(v): return b"\x01" + struct.pack("<i", v)
def b(v): return bytes([v & 255])

def camera(focal, fw, fh, fnum, focus, ap, blades, rot, fov, fit, w, h,
           eye, look, up, hand, px=(10.5, 7.25), uv=(0.3, 0.7)):
    s = d(focal) + d(fw) + d(fh) + d(fnum) + d(focus) + b(ap) + b(blades) + d(rot)
    s += b(fov) + b(fit) + i(w) + i(h)
    for v in eye + look + up: s += d(v)
    s += b(hand)
    s += d(2.0) + d(0.03e-3) + b(255) + i(w) + i(h)       # optics: depth, coc, side
    for k in range(5):                                     # 5 rays
        s += d(px[0] + k) + d(px[1] * k) + d(uv[0]) + d(uv[1] * k / 5)
    for v in (0.1, 0.2, 3.0): s += d(v)                   # a point to project
    s += d(0.4) + d(0.6) + d(0.3) + b(6)                  # warps
    s += bytes(range(1, 38))                               # samplers
    for v in (0, 0, 0, 0, 0, 1, 0, 0, 3, 1, 1, 4): s += d(float(v))  # hits
    s += d(0.5) + d(1e-9) + b(1)
    return s

seeds = {
    "disk.bin": camera(0.05, 0, 0, 2.8, 2, 0, 0, 0, 0, 0, 64, 48, (0, 0, 0), (0, 0, 1), (0, 0, 0), 0),
    "square.bin": camera(0.035, 0.036, 0.024, 1.4, 0.5, 1, 0, 0.3, 0, 1, 320, 200, (1, 2, 3), (1, 2, 10), (0, 1, 0), 1),
    "polygon.bin": camera(0.085, 0, 0, 2, 1e6, 2, 7, -1.2, 0, 0, 33, 17, (1e6, -1e6, 5), (0, 0, 0), (0, 0, 1), 0),
    "breathing.bin": camera(0.1, 0, 0.024, 4, 0.15, 0, 0, 0, 1, 0, 640, 480, (0, 1, -3), (0, 0, 0), (0, 1, 0), 0),
    "pinhole.bin": camera(0.05, 0, 0, 0, 0, 0, 0, 0, 0, 0, 65536, 1, (0, 0, 0), (1, 1, 1), (0, 0, 0), 0),
    "tiny.bin": camera(1e-300, 1e-300, 1e-300, 1e-10, 1e-290, 0, 0, 0, 0, 0, 3, 2, (0, 0, 0), (0, 0, 1e-300), (0, 0, 0), 0),
}
import os
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds", "camera")
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
