"""Telemetry protocol v1 of robot-vp (firmware/common/telemetry.h, models/xbee/telemetry.md).

One message per XBee RF payload: a 4-byte header (version, type, sequence u16) and a body, all
little-endian. `decode(payload)` turns a payload into a dict; `image_request()` and `ping()` build
the PC's commands; `ImageAssembler` puts image chunks back together and checks them.
"""
import struct

VERSION = 1
HEADER = struct.Struct("<BBH")

HELLO, PONG = 0x01, 0x02
POSE, LANDMARKS, TIMING, LINK_STATS = 0x10, 0x11, 0x12, 0x13
IMAGE_INFO, IMAGE_CHUNK, IMAGE_END, NACK = 0x21, 0x22, 0x23, 0x2E
PING, IMAGE_REQUEST = 0x80, 0x81

CAMERA_LEFT, CAMERA_RIGHT, CAMERA_PAIR = 0, 1, 2
FORMAT_GREY8, FORMAT_RGB555 = 0, 1
FRAME_WIDTH, FRAME_HEIGHT = 640, 480

NAMES = {HELLO: "hello", PONG: "pong", POSE: "pose", LANDMARKS: "landmarks", TIMING: "timing",
         LINK_STATS: "link_stats", IMAGE_INFO: "image_info", IMAGE_CHUNK: "image_chunk",
         IMAGE_END: "image_end", NACK: "nack", PING: "ping", IMAGE_REQUEST: "image_request"}

_POSE = struct.Struct("<II6fH")
_LANDMARKS = struct.Struct("<IHB")
_LANDMARK = struct.Struct("<H3f")
_TIMING = struct.Struct("<6I4H")
_LINK_STATS = struct.Struct("<7I")
_IMAGE_INFO = struct.Struct("<BBBBHHIHHI")
_IMAGE_CHUNK = struct.Struct("<BBH")
_IMAGE_END = struct.Struct("<BBHI")


class ProtocolError(ValueError):
    """A payload that is not a well-formed v1 message."""


def _fields(layout, body, names):
    if len(body) != layout.size:
        raise ProtocolError(f"body is {len(body)} bytes, the layout needs {layout.size}")
    return dict(zip(names, layout.unpack(body)))


def decode(payload):
    """One RF payload -> dict with 'type' (name), 'sequence' and the message's fields."""
    payload = bytes(payload)
    if len(payload) < HEADER.size:
        raise ProtocolError(f"payload of {len(payload)} bytes is shorter than the header")
    version, kind, sequence = HEADER.unpack_from(payload)
    if version != VERSION:
        raise ProtocolError(f"protocol version {version}, this decoder reads {VERSION}")
    body = payload[HEADER.size:]
    out = {"type": NAMES.get(kind, f"type_{kind:#04x}"), "sequence": sequence}
    if kind == HELLO:
        if len(body) < 4 or len(body) != 4 + body[3]:
            raise ProtocolError("hello: bad length")
        max_payload, series, n = struct.unpack_from("<HBB", body)
        out.update(max_payload=max_payload, series=series, firmware=body[4:4 + n].decode("ascii", "replace"))
    elif kind == PONG:
        out.update(_fields(struct.Struct("<II"), body, ("token", "time_ms")))
    elif kind == POSE:
        out.update(_fields(_POSE, body, ("keyframe", "time_us", "x_mm", "y_mm", "heading_rad",
                                         "var_x", "var_y", "var_heading", "landmark_count")))
    elif kind == LANDMARKS:
        if len(body) < _LANDMARKS.size:
            raise ProtocolError("landmarks: bad length")
        keyframe, total, count = _LANDMARKS.unpack_from(body)
        if len(body) != _LANDMARKS.size + count * _LANDMARK.size:
            raise ProtocolError(f"landmarks: {count} landmarks need {_LANDMARKS.size + count * _LANDMARK.size} bytes")
        items = [dict(zip(("id", "x_mm", "y_mm", "z_mm"), _LANDMARK.unpack_from(body, _LANDMARKS.size + i * _LANDMARK.size)))
                 for i in range(count)]
        out.update(keyframe=keyframe, total=total, landmarks=items)
    elif kind == TIMING:
        out.update(_fields(_TIMING, body, ("keyframe", "capture_us", "harris_us", "match_us", "ekf_us", "total_us",
                                           "corners_left", "corners_right", "matched", "new_landmarks")))
    elif kind == LINK_STATS:
        out.update(_fields(_LINK_STATS, body, ("messages_sent", "payload_bytes_sent", "messages_dropped",
                                               "bytes_dropped", "updates_coalesced", "tx_failures", "rx_bad_frames")))
    elif kind == IMAGE_INFO:
        out.update(_fields(_IMAGE_INFO, body, ("request_id", "camera", "format", "scale_shift", "width", "height",
                                               "bytes", "chunks", "chunk_bytes", "frame_index")))
    elif kind == IMAGE_CHUNK:
        if len(body) < _IMAGE_CHUNK.size:
            raise ProtocolError("image_chunk: bad length")
        request_id, camera, index = _IMAGE_CHUNK.unpack_from(body)
        out.update(request_id=request_id, camera=camera, index=index, data=body[_IMAGE_CHUNK.size:])
    elif kind == IMAGE_END:
        out.update(_fields(_IMAGE_END, body, ("request_id", "camera", "chunks", "checksum")))
    elif kind == NACK:
        out.update(_fields(struct.Struct("<BB"), body, ("request_type", "reason")))
    elif kind == PING:
        out.update(_fields(struct.Struct("<I"), body, ("token",)))
    elif kind == IMAGE_REQUEST:
        out.update(_fields(struct.Struct("<BBBB"), body, ("request_id", "camera", "format", "scale_shift")))
    return out


def ping(token, sequence=0):
    return HEADER.pack(VERSION, PING, sequence) + struct.pack("<I", token)


def image_request(request_id, camera=CAMERA_LEFT, image_format=FORMAT_GREY8, scale_shift=2, sequence=0):
    return HEADER.pack(VERSION, IMAGE_REQUEST, sequence) + bytes([request_id, camera, image_format, scale_shift])


def grey8(rgb555):
    r, g, b = (rgb555 >> 10) & 31, (rgb555 >> 5) & 31, rgb555 & 31
    return ((77 * r + 150 * g + 29 * b) * 33) >> 10


def scaled_image_bytes(pixel_at, image_format, scale_shift):
    """The bytes the robot sends for a frame: pixel_at(x, y) gives its RGB555 word."""
    width, height = FRAME_WIDTH >> scale_shift, FRAME_HEIGHT >> scale_shift
    out = bytearray()
    for y in range(height):
        for x in range(width):
            p = pixel_at(x << scale_shift, y << scale_shift)
            if image_format == FORMAT_GREY8:
                out.append(grey8(p))
            else:
                out += struct.pack("<H", p)
    return bytes(out)


def fnv1a(data, value=2166136261):
    for b in data:
        value = ((value ^ b) * 16777619) & 0xFFFFFFFF
    return value


class ImageAssembler:
    """Collects image_info / image_chunk / image_end messages; `images` holds finished ones."""

    def __init__(self):
        self.current = {}
        self.images = []

    def add(self, message):
        kind = message["type"]
        if kind == "image_info":
            self.current[message["camera"]] = {"info": message, "chunks": {}}
        elif kind == "image_chunk" and message["camera"] in self.current:
            self.current[message["camera"]]["chunks"][message["index"]] = message["data"]
        elif kind == "image_end" and message["camera"] in self.current:
            entry = self.current.pop(message["camera"])
            info = entry["info"]
            missing = [i for i in range(info["chunks"]) if i not in entry["chunks"]]
            data = b"".join(entry["chunks"].get(i, b"") for i in range(info["chunks"]))
            self.images.append({"info": info, "data": data, "missing_chunks": missing,
                                "checksum_ok": not missing and fnv1a(data) == message["checksum"]
                                and len(data) == info["bytes"]})
            return self.images[-1]
        return None
