#!/usr/bin/env python3
"""mutate.py: damages an artefact the way disks, copies and hand edits do, for the integrity tests.

  mutate.py flip IN OFFSET XOR OUT        byte OFFSET of IN xor XOR (decimal), written to OUT
  mutate.py truncate IN LENGTH OUT        the first LENGTH bytes of IN
  mutate.py unknown-field IN OUT          IN with a field number 99 (varint 1) appended: an
                                          unknown top-level field in binary
  mutate.py edit IN PATTERN REPL COUNT OUT  text IN with the first COUNT matches of the regular
                                          expression PATTERN replaced by REPL (re.sub syntax);
                                          fails unless exactly COUNT were replaced
  mutate.py set IN BLOCK INDEX FIELD VALUE OUT
                                          text IN with the first `FIELD: ...` line of the
                                          INDEX-th (from 0) `BLOCK {` (at any depth, in file
                                          order) set to VALUE (VALUE `-`: the line deleted)
  mutate.py flip-double IN OUT           binary IN with the lowest mantissa byte of the first
                                          double (wire type 1) after the header flipped: the
                                          binary still parses, only its payload changed
  mutate.py strip-digest IN OUT           binary IN without header.payload_sha256 (as fmp wrote
                                          artefacts before it recorded one)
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
    elif op == "set":
        set_in_block(argv[2], argv[3], int(argv[4]), argv[5], argv[6], argv[7])
    elif op == "flip-double":
        data = bytearray(open(argv[2], "rb").read())
        offset = first_double(bytes(data), skip_field=1)
        if offset is None:
            sys.exit("mutate.py: error: no double after the header in %s" % argv[2])
        data[offset] ^= 1
        open(argv[3], "wb").write(bytes(data))
    elif op == "strip-digest":
        open(argv[3], "wb").write(strip_digest(open(argv[2], "rb").read()))
    else:
        sys.exit("mutate.py: error: unknown operation %r" % op)


def read_varint(data, i):
    value, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return value, i


def first_double(data, skip_field=None, start=0, end=None):
    """Offset of the first byte of the first fixed64 value in the message data[start:end], looking
    into length-delimited fields that parse as messages; None if there is none."""
    end = len(data) if end is None else end
    i = start
    try:
        while i < end:
            key, i = read_varint(data, i)
            field, wire = key >> 3, key & 7
            if wire == 0:
                _, i = read_varint(data, i)
            elif wire == 1:
                if field != skip_field:
                    return i
                i += 8
            elif wire == 5:
                i += 4
            elif wire == 2:
                n, i = read_varint(data, i)
                if field != skip_field:
                    inner = first_double(data, None, i, i + n)
                    if inner is not None:
                        return inner
                i += n
            else:
                return None
        return None
    except IndexError:
        return None


def set_in_block(path, block, index, field, value, out):
    lines = open(path).read().split("\n")
    starts = [i for i, line in enumerate(lines) if line.strip() == block + " {"]
    if index >= len(starts):
        sys.exit("mutate.py: error: %s has %d '%s' blocks, not %d" % (path, len(starts), block, index + 1))
    i = starts[index] + 1
    end = lines[starts[index]][: lines[starts[index]].index(block)] + "}"
    while lines[i] != end:
        if lines[i].lstrip().startswith(field + ": "):
            if value == "-":
                del lines[i]
            else:
                lines[i] = lines[i][: len(lines[i]) - len(lines[i].lstrip())] + field + ": " + value
            open(out, "w").write("\n".join(lines))
            return
        i += 1
    sys.exit("mutate.py: error: block %s %d of %s has no field %s" % (block, index, path, field))


def varint(n):
    out = bytearray()
    while True:
        b, n = n & 0x7F, n >> 7
        out.append(b | 0x80 if n else b)
        if not n:
            return bytes(out)


def read_varint(data, i):
    n, shift = 0, 0
    while True:
        b = data[i]
        n |= (b & 0x7F) << shift
        i, shift = i + 1, shift + 7
        if b < 0x80:
            return n, i


def strip_digest(data):
    """The header is field 1, first; the digest is its field 8 (tag 0x42), 64 hex characters, last."""
    assert data[0] == 0x0A, "not a binary artefact"
    length, i = read_varint(data, 1)
    header, rest = data[i:i + length], data[i + length:]
    assert header[-66:-64] == bytes([0x42, 0x40]), "no payload digest at the end of the header"
    header = header[:-66]
    return bytes([0x0A]) + varint(len(header)) + header + rest


if __name__ == "__main__":
    main(sys.argv)
