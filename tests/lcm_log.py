"""A reader of the LCM event-log format (what lcm-logger writes) for the tests' Python: Debian 12
ships no Python LCM module. Each event: sync word 0xEDA1DA01, event number, utime, channel length,
data length (big-endian), the channel, the data."""
import struct

SYNC = 0xEDA1DA01
HEADER = 28


def events(path, growing=False):
    """Yields (utime, channel, data) for each event of the log at `path`. A bad sync word or an
    event running past the end raises ValueError, unless `growing` (a log still being written):
    then the reading stops quietly at the event being written, and a missing file has none."""
    try:
        data = open(path, "rb").read()
    except FileNotFoundError:
        if growing:
            return
        raise
    i = 0
    while i + HEADER <= len(data):
        sync, _num, utime, clen, dlen = struct.unpack(">IqqII", data[i:i + HEADER])
        end = i + HEADER + clen + dlen
        if sync != SYNC or end > len(data):
            if growing:
                return
            what = "bad sync word" if sync != SYNC else "an event cut off"
            raise ValueError(f"{path}: {what} at byte {i}")
        yield utime, data[i + HEADER:i + HEADER + clen].decode(), data[i + HEADER + clen:end]
        i = end
