#!/usr/bin/env python3
"""Prints the SHA-256 of each doftrace EXR named, its time attributes zeroed.

libdofRenderSeconds and libdofReconstructSeconds are the only header values
that change from run to run; with them zeroed, two files whose digests agree
are bit-identical in pixels and in every other attribute.
  scripts/exr-digest.py FILE.exr...
"""
import hashlib
import sys

TIMES = (b"libdofRenderSeconds", b"libdofReconstructSeconds")


def digest(path):
    b = bytearray(open(path, "rb").read())
    for name in TIMES:
        # an EXR attribute: name NUL, type NUL, 4-byte size (8), the double
        key = name + b"\0double\0\x08\0\0\0"
        k = b.find(key)
        if k >= 0:
            b[k + len(key):k + len(key) + 8] = bytes(8)
    return hashlib.sha256(b).hexdigest()


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if len(sys.argv) == 2 else 2)
    for f in sys.argv[1:]:
        print(digest(f))
