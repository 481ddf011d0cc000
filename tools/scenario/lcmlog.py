#!/usr/bin/python3
"""Reads LCM event logs (the files lcm-logger writes and lcm-logplayer replays).

Format (LCM's eventlog): per event, big-endian
  int32 sync 0xEDA1DA01, int64 event number, int64 timestamp (us),
  int32 channel length, int32 data length, channel bytes, data bytes.
Messages decode with the lcm-gen Python types (build/lcm_types/python), which need no
LCM Python binding.
"""
import struct

SYNC = 0xEDA1DA01
_HDR = struct.Struct(">IqqII")


class LogError(Exception):
    pass


def events(path):
    """Yields (timestamp_us, channel, data) for every event in the log at `path`."""
    with open(path, "rb") as f:
        while True:
            hdr = f.read(_HDR.size)
            if not hdr:
                return
            if len(hdr) < _HDR.size:
                return  # a truncated tail (logger killed mid-write) ends the log
            sync, _num, ts, clen, dlen = _HDR.unpack(hdr)
            if sync != SYNC:
                raise LogError(f"{path}: bad sync word 0x{sync:08x} at offset {f.tell() - _HDR.size}")
            chan = f.read(clen)
            data = f.read(dlen)
            if len(chan) < clen or len(data) < dlen:
                return
            yield ts, chan.decode("utf-8", "replace"), data


def decode_channels(path, types):
    """Decodes the channels named in `types` ({channel: lcm type class}).

    Returns {channel: [message, ...]} in log order. Messages that do not decode (wrong
    fingerprint, or truncated: the right fingerprint but too few bytes) are skipped and
    counted in the returned dict under key None.
    """
    out = {c: [] for c in types}
    bad = 0
    for _ts, chan, data in events(path):
        t = types.get(chan)
        if t is None:
            continue
        try:
            out[chan].append(t.decode(data))
        except (ValueError, struct.error, IndexError):
            bad += 1
    out[None] = bad
    return out


class Follower:
    """Reads the events appended to a growing log (lcm-logger flushes every 100 ms).

    poll() returns the complete events written since the last call; a partly written
    event is left for the next call.
    """

    def __init__(self, path):
        self.path = path
        self.offset = 0

    def poll(self):
        out = []
        try:
            f = open(self.path, "rb")
        except FileNotFoundError:
            return out
        with f:
            f.seek(self.offset)
            buf = f.read()
        pos = 0
        while pos + _HDR.size <= len(buf):
            sync, _num, ts, clen, dlen = _HDR.unpack_from(buf, pos)
            if sync != SYNC:
                raise LogError(f"{self.path}: bad sync word at offset {self.offset + pos}")
            end = pos + _HDR.size + clen + dlen
            if end > len(buf):
                break
            chan = buf[pos + _HDR.size:pos + _HDR.size + clen].decode("utf-8", "replace")
            out.append((ts, chan, buf[pos + _HDR.size + clen:end]))
            pos = end
        self.offset += pos
        return out


def main(argv):
    """Lists the channels of a log with their event counts and time span."""
    usage = "usage: /usr/bin/python3 tools/scenario/lcmlog.py LOG   (events per channel of an LCM log)"
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(usage)
        return 0
    if len(argv) != 2:
        print(usage, file=sys.stderr)
        return 2
    counts, first, last = {}, {}, {}
    try:
        for ts, chan, _data in events(argv[1]):
            counts[chan] = counts.get(chan, 0) + 1
            first.setdefault(chan, ts)
            last[chan] = ts
    except (OSError, LogError) as e:
        print("lcmlog: %s" % e, file=sys.stderr)
        return 1
    for chan in sorted(counts):
        print("%-40s %8d events  %.3f s" % (chan, counts[chan], (last[chan] - first[chan]) * 1e-6))
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv))
