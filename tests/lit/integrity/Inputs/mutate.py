#!/usr/bin/env python3
"""mutate.py: damages an artefact the way disks, copies and hand edits do, for the integrity tests.

  mutate.py flip IN OFFSET XOR OUT        byte OFFSET of IN xor XOR (decimal), written to OUT
  mutate.py truncate IN LENGTH OUT        the first LENGTH bytes of IN
  mutate.py unknown-field IN OUT          IN with a field number 99 (varint 1) appended: an
                                          unknown top-level field in binary
  mutate.py edit IN PATTERN REPL COUNT OUT  text IN with the first COUNT matches of the regular
                                          expression PATTERN replaced by REPL (re.sub syntax);
                                          fails unless exactly COUNT were replaced
"""
import re
import sys


def main(argv):
    op = argv[1]
    if op == "flip":
        data = bytearray(open(argv[2], "rb").read())
        data[int(argv[3])] ^= int(argv[4])
        open(argv[5], "wb").write(bytes(data))
    elif op == "truncate":
        open(argv[4], "wb").write(open(argv[2], "rb").read()[: int(argv[3])])
    elif op == "unknown-field":
        open(argv[3], "wb").write(open(argv[2], "rb").read() + bytes([0x98, 0x06, 0x01]))
    elif op == "edit":
        text = open(argv[2]).read()
        count = int(argv[5])
        out, n = re.subn(argv[3], argv[4], text, count=count, flags=re.M)
        if n != count:
            sys.exit("mutate.py: error: %r matched %d times in %s, expected %d" % (argv[3], n, argv[2], count))
        open(argv[6], "w").write(out)
    else:
        sys.exit("mutate.py: error: unknown operation %r" % op)


if __name__ == "__main__":
    main(sys.argv)
