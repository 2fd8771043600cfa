"""A small RoadRunner FlightRecorder log writer for tests, written from the upstream writers' source.

Revision 0 follows acmerobotics/road-runner-ftc ``RoadRunner/src/main/java/com/acmerobotics/roadrunner/ftc/
LogFile.kt`` (``LogWriter``, ``schemaOfClass``), revision 1 acmerobotics/ftc-dashboard
``DashboardCore/src/main/java/com/acmerobotics/dashboard/log/LogWriter.kt`` and ``LogSchemas.kt``. Both:
"RR", an int16 revision, then a channel definition (int32 0, name, schema) the first time a channel is
written and a message (int32 1, channel index, value) for every write. Everything is big-endian
(``java.nio.ByteBuffer``'s default). Revision 0 reproduces its writer's quirk: ``ArraySchema.encodedSize()``
counts 8 bytes but ``encode`` writes 4, and the whole allocated buffer is written, so a definition ends
with 4 zero bytes per array schema it contains. Revision 1 sizes arrays right (and checks the buffer is
full), so it has no padding.

Schemas are given as Python values: ``"int"``, ``"long"``, ``"double"``, ``"string"``, ``"boolean"``; a dict
for a struct; ``("enum", [names])``; ``("array", element_schema)``. Values: dicts for structs, constant
names for enums, lists for arrays. Struct fields: revision 0 stores them sorted by name (``schemaOfClass``
builds a ``TreeMap``); revision 1 builds its field map with ``associate`` over the class's reflected
properties, no sorting, so here they keep the dict's order.
"""

from __future__ import annotations

import struct

_TAGS = {"int": 1, "long": 2, "double": 3, "string": 4, "boolean": 5}


def _string(text: str) -> bytes:
    raw = text.encode("utf-8")
    return struct.pack(">i", len(raw)) + raw


def _field_names(schema: dict, sort_fields: bool) -> list:
    return sorted(schema) if sort_fields else list(schema)


def encode_schema(schema: object, sort_fields: bool = True) -> bytes:
    """The schema's bytes (without revision-0 padding); struct fields sorted by name unless told not to."""
    if isinstance(schema, dict):
        out = struct.pack(">ii", 0, len(schema))
        for name in _field_names(schema, sort_fields):
            out += _string(name) + encode_schema(schema[name], sort_fields)
        return out
    if isinstance(schema, tuple) and schema[0] == "enum":
        return struct.pack(">ii", 6, len(schema[1])) + b"".join(_string(c) for c in schema[1])
    if isinstance(schema, tuple) and schema[0] == "array":
        return struct.pack(">i", 7) + encode_schema(schema[1], sort_fields)
    return struct.pack(">i", _TAGS[schema])


def count_arrays(schema: object) -> int:
    """How many array schemas ``schema`` contains, nested ones included."""
    if isinstance(schema, dict):
        return sum(count_arrays(s) for s in schema.values())
    if isinstance(schema, tuple) and schema[0] == "array":
        return 1 + count_arrays(schema[1])
    return 0


def encode_value(schema: object, value: object, sort_fields: bool = True) -> bytes:
    """A message value's bytes under ``schema`` (struct fields in the same order as :func:`encode_schema`)."""
    if isinstance(schema, dict):
        return b"".join(
            encode_value(schema[name], value[name], sort_fields) for name in _field_names(schema, sort_fields)
        )
    if isinstance(schema, tuple) and schema[0] == "enum":
        return struct.pack(">i", schema[1].index(value))
    if isinstance(schema, tuple) and schema[0] == "array":
        items = b"".join(encode_value(schema[1], v, sort_fields) for v in value)
        return struct.pack(">i", len(value)) + items
    fmt = {"int": ">i", "long": ">q", "double": ">d", "boolean": ">B"}
    if schema == "string":
        return _string(value)
    if schema == "boolean":
        return struct.pack(">B", 1 if value else 0)
    return struct.pack(fmt[schema], value)


class RRLogWriter:
    """Builds a log in memory: ``write(channel, schema, value)`` then ``bytes()``."""

    def __init__(self, revision: int = 1):
        self.revision = revision
        self._sort_fields = revision == 0
        self._out = bytearray(b"RR" + struct.pack(">h", revision))
        self._channels: dict[str, int] = {}

    def define(self, channel: str, schema: object) -> None:
        """Write a channel definition (done automatically by the first :meth:`write`)."""
        self._channels[channel] = len(self._channels)
        self._out += struct.pack(">i", 0) + _string(channel) + encode_schema(schema, self._sort_fields)
        if self.revision == 0:
            self._out += bytes(4 * count_arrays(schema))

    def write(self, channel: str, schema: object, value: object) -> None:
        """Write one message, defining the channel first if it is new."""
        if channel not in self._channels:
            self.define(channel, schema)
        self._out += struct.pack(">ii", 1, self._channels[channel]) + encode_value(
            schema, value, self._sort_fields
        )

    def bytes(self) -> bytes:
        return bytes(self._out)


# The RoadRunner quickstart's message schemas: the public fields of its messages/*.java classes
# (TwoDeadWheelInputsMessage, MecanumCommandMessage, PoseMessage) and of road-runner-ftc's
# PositionVelocityPair (Encoders.kt; later versions add rawPosition and rawVelocity, see
# POSITION_VELOCITY_RAW). Channels: TWO_DEAD_WHEEL_INPUTS (TwoDeadWheelLocalizer.java), MECANUM_COMMAND,
# TARGET_POSE, ESTIMATED_POSE (MecanumDrive.java).
POSITION_VELOCITY = {"position": "int", "velocity": "int"}
POSITION_VELOCITY_RAW = {"position": "int", "velocity": "int", "rawPosition": "int", "rawVelocity": "int"}
TWO_DEAD_WHEEL_INPUTS = {
    "timestamp": "long",
    "par": POSITION_VELOCITY,
    "perp": POSITION_VELOCITY,
    "yaw": "double",
    "pitch": "double",
    "roll": "double",
    "xRotationRate": "double",
    "yRotationRate": "double",
    "zRotationRate": "double",
}
MECANUM_COMMAND = {
    "timestamp": "long",
    "voltage": "double",
    "leftFrontPower": "double",
    "leftBackPower": "double",
    "rightBackPower": "double",
    "rightFrontPower": "double",
}
POSE = {"timestamp": "long", "x": "double", "y": "double", "heading": "double"}


def pose_message(stamp_ns: int, pose) -> dict:
    """A PoseMessage (TARGET_POSE, ESTIMATED_POSE) of ``pose`` (x, y, heading)."""
    return {"timestamp": stamp_ns, "x": float(pose[0]), "y": float(pose[1]), "heading": float(pose[2])}


def quickstart_log(revision: int = 1, n: int = 5) -> bytes:
    """A log of ``n`` quickstart loops 20 ms apart, each writing TARGET_POSE (x = k), then
    TWO_DEAD_WHEEL_INPUTS (par = 100 k), ESTIMATED_POSE (x = 0.1 k) and MECANUM_COMMAND (12.5 - 0.1 k V),
    100 ns apart."""
    w = RRLogWriter(revision)
    for k in range(n):
        stamp = 5_000_000_000 + k * 20_000_000
        w.write("TARGET_POSE", POSE, {"timestamp": stamp, "x": float(k), "y": 0.0, "heading": 0.0})
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            {
                "timestamp": stamp + 100,
                "par": {"position": 100 * k, "velocity": 5000},
                "perp": {"position": -k, "velocity": -50},
                "yaw": 0.01 * k,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 0.5,
            },
        )
        w.write("ESTIMATED_POSE", POSE, {"timestamp": stamp + 200, "x": 0.1 * k, "y": 0.0, "heading": 0.0})
        w.write(
            "MECANUM_COMMAND",
            MECANUM_COMMAND,
            {
                "timestamp": stamp + 300,
                "voltage": 12.5 - 0.1 * k,
                "leftFrontPower": 0.1,
                "leftBackPower": 0.2,
                "rightBackPower": 0.3,
                "rightFrontPower": 0.4,
            },
        )
    return w.bytes()


# The quickstart's MecanumLocalizerInputsMessage (MecanumDrive.java's DriveLocalizer writes it every
# localizer update): the four drive encoders' PositionVelocityPair and the IMU's yaw, pitch, roll (rad).
MECANUM_LOCALIZER_INPUTS = {
    "timestamp": "long",
    "leftFront": POSITION_VELOCITY,
    "leftBack": POSITION_VELOCITY,
    "rightBack": POSITION_VELOCITY,
    "rightFront": POSITION_VELOCITY,
    "yaw": "double",
    "pitch": "double",
    "roll": "double",
}


def downsampled(stamps_ns, max_period_ns: int = 50_000_000) -> list[bool]:
    """Which of the writes at ``stamps_ns`` (never decreasing) road-runner-ftc's
    ``DownsampledWriter(channel, max_period_ns)`` passes to the log: a write at ``now`` goes through when
    ``now >= next``, and then ``next = (now / max_period + 1) * max_period`` (integer division), at most
    one write per ``max_period_ns`` slot of the clock. The quickstart writes MECANUM_COMMAND, TARGET_POSE,
    ESTIMATED_POSE and DRIVE_COMMAND through one with 50 ms."""
    passed, next_write = [], 0
    for now in stamps_ns:
        passed.append(now >= next_write)
        if passed[-1]:
            next_write = (now // max_period_ns + 1) * max_period_ns
    return passed
