"""Seed corpora of the fuzz targets (fuzz/*_fuzz.cpp), made from the real files in ../shared/data
and the tree's own worlds, tasks and profiles, in each target's input format. Deterministic: the
same files give the same seeds. Large files give their first bytes (a head cut at a line or a
record: the readers must also take a file cut short)."""
import glob
import os
import struct
import zlib

HEAD = 64 * 1024  # bytes of a large file a seed keeps


def _read(path, limit=None):
    with open(path, "rb") as f:
        data = f.read() if limit is None else f.read(limit)
    return data


def _head_lines(path, limit=HEAD):
    data = _read(path, limit)
    cut = data.rfind(b"\n")
    return data[: cut + 1] if cut > 0 and len(data) == limit else data


def _files(pattern):
    return sorted(glob.glob(pattern))


def _course_map_to_pgm(text):
    """A course .map as the YAML and P5 PGM that ./mbot slam writes (occupied 0, free 254)."""
    tok = text.split()
    ox, oy, w, h, res = float(tok[0]), float(tok[1]), int(tok[2]), int(tok[3]), float(tok[4])
    cells = [int(v) for v in tok[5 : 5 + w * h]]
    rows = []
    for r in range(h):
        y = h - 1 - r
        rows.append(bytes(0 if v > 0 else (254 if v < 0 else 205) for v in cells[y * w : (y + 1) * w]))
    pgm = b"P5\n%d %d\n255\n" % (w, h) + b"".join(rows)
    yaml = ("image: map.pgm\nresolution: %g\norigin: [%g, %g, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % (res, ox, oy))
    return yaml.encode(), pgm


def _lcm_log_events(path, per_channel=3):
    """The first messages of each channel of an LCM log (the data of its records)."""
    data, at, seen, out = _read(path), 0, {}, []
    while at + 28 <= len(data):
        sync, _, _, clen, dlen = struct.unpack(">IqqII", data[at : at + 28])
        if sync != 0xEDA1DA01:
            break
        chan = data[at + 28 : at + 28 + clen].decode("ascii", "replace")
        body = data[at + 28 + clen : at + 28 + clen + dlen]
        at += 28 + clen + dlen
        if seen.get(chan, 0) < per_channel:
            seen[chan] = seen.get(chan, 0) + 1
            out.append(("%s_%d" % (chan, seen[chan]), body))
    return out


def _png(w, h, pixels):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + pixels[y * w : (y + 1) * w] for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def _dxl_crc(data):
    crc = 0
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def _dxl_status(ident, error, params):
    body = bytes([0xFF, 0xFF, 0xFD, 0x00, ident]) + struct.pack("<H", len(params) + 4) + bytes([0x55, error]) + params
    return body + struct.pack("<H", _dxl_crc(body))


def _board_frame(topic, payload):
    cs = lambda b: 255 - sum(b) % 256  # noqa: E731
    ln = struct.pack("<H", len(payload))
    tp = struct.pack("<H", topic)
    return b"\xff\xfe" + ln + bytes([cs(ln)]) + tp + payload + bytes([cs(tp + payload)])


def _board_seeds():
    pose = _board_frame(210, struct.pack("<qfff", 1000, 0.1, 0.2, 0.3))
    enc = _board_frame(221, struct.pack("<qqqqiiii", 1000, 10, -10, 0, 1, -1, 0, 10000))
    vel = _board_frame(234, struct.pack("<qfff", 1000, 0.2, 0.0, 0.1))
    return {"stream": b"\x10" + pose + enc + vel, "one_byte_chunks": b"\x00" + enc + pose}


def _rplidar_seeds():
    health = b"\xa5\x5a\x03\x00\x00\x00\x06" + b"\x00\x00\x00"
    info = b"\xa5\x5a\x14\x00\x00\x00\x04" + bytes([0x18, 0x1d, 0x01, 0x05]) + bytes(range(16))
    nodes = b""
    for i in range(40):
        angle = (i * 9 * 64) & 0x7FFF
        start = 1 if i == 0 else 0
        nodes += bytes([(15 << 2) | (start ^ 1) << 1 | start, ((angle & 0x7F) << 1) | 1, angle >> 7]) + struct.pack("<H", 4000)
    scan = b"\xa5\x5a\x05\x00\x00\x40\x81" + nodes
    return {"health": b"\x20" + health, "info_then_scan": b"\x40" + health + info + scan}


def seeds(target, shared, src):
    """{name: bytes} for one target."""
    d = lambda p: os.path.join(shared, "data", p)  # noqa: E731
    s = lambda p: os.path.join(src, p)  # noqa: E731
    name = lambda p: os.path.basename(p)  # noqa: E731
    out = {}
    if target == "course_map":
        for p in _files(d("botlab/maps/*.map")) + _files(d("botlab/astar/*.map")):
            out[name(p)] = _read(p)
    elif target == "map_yaml":
        for p in _files(d("botlab/astar/*.map")):
            yaml, pgm = _course_map_to_pgm(_read(p).decode())
            out[name(p) + ".yaml"] = yaml + b"\0" + pgm
        out["ascii_p2"] = b"image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n\0P2\n2 2\n255\n0 254\n205 0\n"
    elif target in ("world_toml", "task_toml", "settings_toml"):
        pattern = {"world_toml": "sim/worlds/*.toml", "task_toml": "config/tasks/*.toml",
                   "settings_toml": "config/[!l]*/*.toml"}[target]
        for p in _files(s(pattern)):
            out[name(p)] = _read(p)
    elif target == "carmen":
        out["intel_head.clf"] = _head_lines(d("carmen/intel.rebuilt.clf"))
    elif target == "relations":
        rel = _head_lines(d("carmen/intel.relations"), 16 * 1024)
        stamps = sorted({float(t) for line in rel.decode().splitlines() for t in line.split()[:2]})
        traj = "".join("%.6f %.3f 0 0\n" % (t, 0.01 * i) for i, t in enumerate(stamps)).encode()
        out["intel_head"] = rel + b"\0" + traj
    elif target == "movingai_map":
        for p in _files(d("movingai/*.map")):
            out[name(p)] = _read(p)
    elif target == "movingai_scen":
        for p in _files(d("movingai/*.scen")):
            out[name(p)] = _head_lines(p, 8 * 1024)
    elif target == "course_poses":
        for p in _files(d("botlab/astar/*_poses.txt")):
            out[name(p)] = _read(p)
    elif target == "calibration":
        out["motor_calibration"] = b"\x00" + _read(s("config/motor_calibration.toml"))
        out["camera_yaml"] = (b"\x01%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
                              b"   rows: 3\n   cols: 3\n   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
                              b"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                              b"   data: [ 0.1, -0.2, 0., 0., 0. ]\n")
        out["intrinsics_text"] = b"\x02600,600,320,240"
    elif target == "lcm_log":
        for p in _files(d("botlab/logs/*.log")):
            out[name(p) + ".head"] = _read(p, HEAD)
    elif target == "lcm_messages":
        for p in _files(d("botlab/logs/*.log")):
            for chan, body in _lcm_log_events(p):
                out["%s_%s" % (name(p)[:12], chan)] = body
        out["zero_bodies"] = bytes(64)
    elif target == "dynamixel":
        out["status_ping"] = b"\x08" + _dxl_status(1, 0, bytes([0x06, 0x04, 0x26]))
        out["status_read"] = b"\x02" + _dxl_status(2, 0, struct.pack("<I", 512)) + _dxl_status(3, 0x80, b"")
    elif target == "image":
        for p in _files(d("apriltag/photos_apriltag36h11/*.jpg")):
            out[name(p)] = b"\x00" + _read(p)
        pix = bytes((x * 16 + y * 16) & 0xFF for y in range(16) for x in range(16))
        out["gray.png"] = b"\x01" + _png(16, 16, pix)
        out["gray.pgm"] = b"\x02" + b"P5\n16 16\n255\n" + pix
    elif target == "checkpoint":
        cells = bytes([0, 0x9C, 0x64, 0]) * 4  # 4x4 cells: free, occupied, unknown
        head = b"mode full\nutime 5000000\npose 0.5 0.25 0.1\nodom 0.5 0.2 0.1\nprocessed 40\n"
        tail = b"grid 4 4 0.05 -0.1 -0.1\nfrozen 1\n" + cells + bytes([1, 0, 1, 0]) * 4
        out["slam"] = (b"\x00mbot-slam-checkpoint 2\n" + head + b"likelihood 0.35 0.42\n"
                       + tail)
        out["slam_v1"] = b"\x00mbot-slam-checkpoint 1\n" + head + tail
        out["exploration"] = b"\x01mbot-exploration-checkpoint 1\nt0 1.5\nhome 0 0 0\n"
    elif target == "board_frames":
        out.update(_board_seeds())
    elif target == "rplidar":
        out.update(_rplidar_seeds())
    else:
        raise KeyError(target)
    return out


def write_seeds(target, shared, src, dest):
    os.makedirs(dest, exist_ok=True)
    for f in os.listdir(dest):
        os.remove(os.path.join(dest, f))
    made = seeds(target, shared, src)
    for n, data in made.items():
        with open(os.path.join(dest, n.replace("/", "_")), "wb") as f:
            f.write(data)
    return len(made)
