"""FlightRecorder logs decoded: upstream's own bytes, bytes worked by hand, and tests/rrlog_writer.py's."""

import re
import struct

import pytest
from rrlog_writer import RRLogWriter, quickstart_log

from basebot_plan.drive.drive_log import drive_log_from_flight_log
from basebot_plan.drive.flight_recorder import ArraySchema, EnumSchema, StructSchema, read_flight_recorder_log
from basebot_plan.errors import LogFormatError, ParameterError

NESTED = {
    "name": "string",
    "flags": ("array", "boolean"),
    "grid": ("array", ("array", "int")),
    "mode": ("enum", ["IDLE", "DRIVE"]),
    "pose": {"x": "double", "n": "long"},
}
NESTED_VALUE = {
    "name": "hé",
    "flags": [True, False],
    "grid": [[1, 2], [], [-3]],
    "mode": "DRIVE",
    "pose": {"x": -1.5, "n": 2**40},
}


def test_hand_built_bytes_decode():
    # "RR", revision 1; define channel 0 "T" as long; one message 7; written out by hand from the format
    data = (
        b"RR"
        + struct.pack(">h", 1)
        + struct.pack(">ii", 0, 1)
        + b"T"
        + struct.pack(">i", 2)
        + struct.pack(">iiq", 1, 0, 7)
    )
    log = read_flight_recorder_log(data)
    assert log.revision == 1 and log.complete
    assert log.schemas == {"T": "long"} and log.messages == {"T": [7]}


# acmerobotics/road-runner-ftc RoadRunner/src/test/java/com/acmerobotics/roadrunner/ftc/LogWriterTest.kt,
# testEncoding: upstream's own expected output (copied verbatim) of its revision-0 LogWriter for
# Data(w=true, x=1, y=2L, z=3.0, s="hello", n=Nested(m=PrimitiveSchema.DOUBLE)) written three times to
# TEST_CHANNEL, then data.n once to TEST_CHANNEL2.
# fmt: off
UPSTREAM_LOGWRITERTEST_BYTES = bytes(
    [
        82, 82, 0, 0, 0, 0, 0, 0, 0, 0, 0, 12, 84, 69, 83, 84, 95, 67, 72, 65,
        78, 78, 69, 76, 0, 0, 0, 0, 0, 0, 0, 6, 0, 0, 0, 1, 110, 0, 0, 0,
        0, 0, 0, 0, 1, 0, 0, 0, 1, 109, 0, 0, 0, 6, 0, 0, 0, 5, 0, 0,
        0, 3, 73, 78, 84, 0, 0, 0, 4, 76, 79, 78, 71, 0, 0, 0, 6, 68, 79, 85,
        66, 76, 69, 0, 0, 0, 6, 83, 84, 82, 73, 78, 71, 0, 0, 0, 7, 66, 79, 79,
        76, 69, 65, 78, 0, 0, 0, 1, 115, 0, 0, 0, 4, 0, 0, 0, 1, 119, 0, 0,
        0, 5, 0, 0, 0, 1, 120, 0, 0, 0, 1, 0, 0, 0, 1, 121, 0, 0, 0, 2,
        0, 0, 0, 1, 122, 0, 0, 0, 3, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0,
        2, 0, 0, 0, 5, 104, 101, 108, 108, 111, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0,
        0, 0, 2, 64, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,
        0, 0, 2, 0, 0, 0, 5, 104, 101, 108, 108, 111, 1, 0, 0, 0, 1, 0, 0, 0,
        0, 0, 0, 0, 2, 64, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0,
        0, 0, 0, 0, 2, 0, 0, 0, 5, 104, 101, 108, 108, 111, 1, 0, 0, 0, 1, 0,
        0, 0, 0, 0, 0, 0, 2, 64, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
        0, 0, 13, 84, 69, 83, 84, 95, 67, 72, 65, 78, 78, 69, 76, 50, 0, 0, 0, 0,
        0, 0, 0, 1, 0, 0, 0, 1, 109, 0, 0, 0, 6, 0, 0, 0, 5, 0, 0, 0,
        3, 73, 78, 84, 0, 0, 0, 4, 76, 79, 78, 71, 0, 0, 0, 6, 68, 79, 85, 66,
        76, 69, 0, 0, 0, 6, 83, 84, 82, 73, 78, 71, 0, 0, 0, 7, 66, 79, 79, 76,
        69, 65, 78, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2,
    ]
)
# fmt: on


def test_upstream_revision0_writer_test_bytes_decode_and_the_test_writer_matches_them():
    log = read_flight_recorder_log(UPSTREAM_LOGWRITERTEST_BYTES)
    assert log.revision == 0 and log.complete
    primitive = EnumSchema(("INT", "LONG", "DOUBLE", "STRING", "BOOLEAN"))  # PrimitiveSchema's constants
    nested = StructSchema((("m", primitive),))
    assert log.schemas == {
        "TEST_CHANNEL": StructSchema(
            (("n", nested), ("s", "string"), ("w", "boolean"), ("x", "int"), ("y", "long"), ("z", "double"))
        ),  # TreeMap order
        "TEST_CHANNEL2": nested,
    }
    data = {"n": {"m": "DOUBLE"}, "s": "hello", "w": True, "x": 1, "y": 2, "z": 3.0}
    assert log.messages == {"TEST_CHANNEL": [data, data, data], "TEST_CHANNEL2": [{"m": "DOUBLE"}]}
    # tests/rrlog_writer.py, given the same writes, reproduces upstream's bytes exactly
    enum = ("enum", ["INT", "LONG", "DOUBLE", "STRING", "BOOLEAN"])
    schema = {"w": "boolean", "x": "int", "y": "long", "z": "double", "s": "string", "n": {"m": enum}}
    w = RRLogWriter(0)
    for _ in range(3):
        w.write("TEST_CHANNEL", schema, data)
    w.write("TEST_CHANNEL2", {"m": enum}, {"m": "DOUBLE"})
    assert w.bytes() == UPSTREAM_LOGWRITERTEST_BYTES


# One channel "C" of a class Sample(ok: Boolean, v: Array<Int>) written once as Sample(true, [5, -1]), worked
# by hand from the writers' source. Revision 0 (road-runner-ftc LogFile.kt): LogWriter("C", obj);
# schemaOfClass gives StructSchema(TreeMap{ok: BOOLEAN, v: ArraySchema(INT)}). Revision 1 (ftc-dashboard
# log/LogWriter.kt, LogSchemas.kt): the same fields as ReflectedClassSchema{ok: BooleanSchema,
# v: ArraySchema(IntSchema)} (tags from EntrySchema.Registry).
HAND_DEFINITION = (
    "00000000"  # putInt(0): schema (channel definition) entry
    "00000001"
    "43"  # putInt(chBytes.size = 1), put("C")
    "00000000"  # struct tag 0
    "00000002"  # putInt(fields.size = 2)
    "00000002"
    "6f6b"  # field name "ok": length 2, UTF-8 bytes
    "00000005"  #   BOOLEAN tag 5
    "00000001"
    "76"  # field name "v": length 1, UTF-8 byte
    "00000007"  #   ARRAY tag 7 ...
    "00000001"  #   ... then the element schema: INT tag 1
)
HAND_MESSAGE = (
    "00000001"  # putInt(1): message entry
    "00000000"  # putInt(index = 0): the first channel
    "01"  # ok: put(1) (true)
    "00000002"  # v: putInt(a.size = 2)
    "00000005"
    "ffffffff"  # v[0] = 5, v[1] = -1 (two's complement int32)
)
# revision 0: allocate(8 + 1 + encodedSize) with encodedSize = 8 + (4 + 2 + 4) + (4 + 1 + (8 + 4)) = 35
# (ArraySchema counts 8 + 4), i.e. 44 bytes, of which the definition above writes 40: 4 zero bytes follow.
HAND_REV0 = bytes.fromhex("52520000" + HAND_DEFINITION + "00000000" + HAND_MESSAGE)
# revision 1: "RR" + putShort(VERSION = 1); schemaSize = 8 + 10 + (4 + 1 + (4 + 4)) = 31, buffer 40 bytes,
# all written (require(!buffer.hasRemaining())): no padding.
HAND_REV1 = bytes.fromhex("52520001" + HAND_DEFINITION + HAND_MESSAGE)


@pytest.mark.parametrize(("revision", "raw"), [(0, HAND_REV0), (1, HAND_REV1)], ids=["rev0", "rev1"])
def test_hand_derived_upstream_bytes_decode_in_both_revisions(revision, raw):
    assert len(raw) == 4 + (44 if revision == 0 else 40) + 21
    log = read_flight_recorder_log(raw)
    assert log.revision == revision and log.complete
    assert log.schemas == {"C": StructSchema((("ok", "boolean"), ("v", ArraySchema("int"))))}
    assert log.messages == {"C": [{"ok": True, "v": [5, -1]}]}
    w = RRLogWriter(revision)
    w.write("C", {"ok": "boolean", "v": ("array", "int")}, {"ok": True, "v": [5, -1]})
    assert w.bytes() == raw


def test_hand_derived_bytes_need_the_right_revision():
    # revision 0's body under a revision-1 header: the 4 padding bytes read as a definition entry, and the
    # message after it as garbage; the reverse reads the message's first bytes as padding
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(HAND_REV1[:4] + HAND_REV0[4:])
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(HAND_REV0[:4] + HAND_REV1[4:])


@pytest.mark.parametrize("revision", [0, 1])
def test_nested_schemas_round_trip_in_both_revisions(revision):
    w = RRLogWriter(revision)
    w.write("A", NESTED, NESTED_VALUE)
    w.write("B", "double", 2.5)
    w.write("A", NESTED, {**NESTED_VALUE, "mode": "IDLE", "grid": []})
    raw = w.bytes()
    log = read_flight_recorder_log(raw)
    assert log.revision == revision
    assert log.messages["A"] == [NESTED_VALUE, {**NESTED_VALUE, "mode": "IDLE", "grid": []}]
    assert log.messages["B"] == [2.5]
    schema = log.schemas["A"]
    assert isinstance(schema, StructSchema)
    fields = dict(schema.fields)
    # revision 0 stores struct fields sorted (road-runner-ftc's TreeMap), revision 1 in the writer's order
    assert [name for name, _ in schema.fields] == (sorted(NESTED) if revision == 0 else list(NESTED))
    assert fields["grid"] == ArraySchema(ArraySchema("int"))
    assert fields["mode"] == EnumSchema(("IDLE", "DRIVE"))


def test_revision_zero_padding_is_three_arrays_times_four_bytes():
    # NESTED has 3 array schemas (flags, grid, grid's element): revision 0 adds 12 zero bytes
    r0, r1 = RRLogWriter(0), RRLogWriter(1)
    for w in (r0, r1):
        w.define("A", NESTED)
    assert len(r0.bytes()) - len(r1.bytes()) == 12
    # a revision-1 body under a revision-0 header misreads: the padding is expected and missing
    relabelled = r1.bytes()[:2] + struct.pack(">h", 0) + r1.bytes()[4:] + struct.pack(">ii", 1, 0)
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(relabelled)


def test_truncated_log_says_where_and_keeps_what_came_before():
    raw = quickstart_log()
    full = read_flight_recorder_log(raw)
    cut = raw[:-10]  # inside the last MECANUM_COMMAND message
    with pytest.raises(LogFormatError, match="truncated") as info:
        read_flight_recorder_log(cut)
    err = info.value
    last_entry = len(raw) - (8 + 8 + 5 * 8)  # type, channel index, timestamp, five doubles
    assert err.offset == last_entry and str(last_entry) in str(err)
    assert err.entry_index == 4 + 4 * 5 - 1  # 4 definitions + 20 messages, the last one broken
    partial = err.partial
    assert partial.messages["TWO_DEAD_WHEEL_INPUTS"] == full.messages["TWO_DEAD_WHEEL_INPUTS"]
    assert partial.messages["MECANUM_COMMAND"] == full.messages["MECANUM_COMMAND"][:4]
    with pytest.warns(UserWarning, match="truncated"):
        lenient = read_flight_recorder_log(cut, strict=False)
    assert not lenient.complete and len(lenient.messages["MECANUM_COMMAND"]) == 4
    # the partial log still gives drive signals
    assert len(drive_log_from_flight_log(lenient).time_s) == 5


def test_corrupt_entries_and_headers_raise_log_format_error():
    raw = quickstart_log()
    with pytest.raises(LogFormatError, match="unknown entry type 9"):
        read_flight_recorder_log(raw + struct.pack(">i", 9))
    with pytest.raises(LogFormatError, match="channel index 42"):
        read_flight_recorder_log(raw + struct.pack(">ii", 1, 42))
    with pytest.raises(LogFormatError, match="magic"):
        read_flight_recorder_log(b"XX\x00\x00")
    with pytest.raises(LogFormatError, match="revision 7"):
        read_flight_recorder_log(b"RR\x00\x07")
    with pytest.raises(LogFormatError, match="schema tag 12"):
        read_flight_recorder_log(b"RR\x00\x01" + struct.pack(">ii", 0, 1) + b"T" + struct.pack(">i", 12))


def test_joined_logs_restart_channel_indices(tmp_path):
    first, second = RRLogWriter(0), RRLogWriter(1)
    first.write("A", "int", 1)
    second.write("B", "double", 2.0)  # index 0 again, in the second log
    second.write("A", "int", 3)
    path = tmp_path / "joined.log"
    path.write_bytes(first.bytes() + second.bytes())
    log = read_flight_recorder_log(path)
    assert log.messages == {"A": [1, 3], "B": [2.0]}


# Hostile counts, built by hand from the module doc's grammar. Channel "A" is an array of empty structs:
# "RR", revision 1 (offset 0); definition (offset 4): int32 0, string "A" (int32 1, "A"), schema int32 7
# (array) then int32 0, int32 0 (struct of no fields); message (offset 25): int32 1, int32 0 (channel
# 0), then the array's int32 count at offset 33, and nothing after it.
def _empty_struct_array_log(*counts: int) -> bytes:
    definition = struct.pack(">ii", 0, 1) + b"A" + struct.pack(">iii", 7, 0, 0)
    return b"RR" + struct.pack(">h", 1) + definition + b"".join(struct.pack(">iii", 1, 0, n) for n in counts)


@pytest.mark.parametrize("count", [1, 10**6, 2**31 - 1])
def test_an_array_count_that_cannot_fit_in_the_bytes_left_is_rejected_at_once(count):
    # the 37-byte file of issue 11 with 2**31 - 1 asked for 200 GB of empty dicts; 0 bytes are left after
    # the count, and no array holds more elements than the bytes left, even of zero-size elements
    raw = _empty_struct_array_log(count)
    assert len(raw) == 37
    with pytest.raises(LogFormatError) as info:
        read_flight_recorder_log(raw)
    err = info.value
    assert err.offset == 25 and err.entry_index == 1  # the message entry
    assert f"array length {count} at offset 33" in str(err) and "0 bytes left" in str(err)
    assert err.partial.schemas == {"A": ArraySchema(StructSchema(()))} and err.partial.messages == {"A": []}


def test_the_hostile_log_with_strict_false_warns_and_returns_the_definition():
    raw = _empty_struct_array_log(2**31 - 1)
    with pytest.warns(UserWarning, match="array length 2147483647 at offset 33"):
        log = read_flight_recorder_log(raw, strict=False)
    assert not log.complete and "byte offset 25" in log.error
    assert log.schemas == {"A": ArraySchema(StructSchema(()))} and log.messages == {"A": []}


# (bytes after the header, offset of the entry, offset of the count, its name): the grammar's other counts
_HOSTILE_COUNTS = [
    (struct.pack(">ii", 0, 2**31 - 1), 4, 8, "string length"),  # the channel name's length
    (struct.pack(">ii", 0, 1) + b"A" + struct.pack(">ii", 0, 2**31 - 1), 4, 17, "struct field count"),
    # a struct of 2 fields needs 16 bytes at least (name length and tag of each); 12 are left
    (struct.pack(">ii", 0, 1) + b"A" + struct.pack(">ii", 0, 2) + bytes(12), 4, 17, "struct field count"),
    (struct.pack(">ii", 0, 1) + b"A" + struct.pack(">ii", 6, 2**31 - 1), 4, 17, "enum constant count"),
    # channel "A" an array of doubles (tags 7, 3); a message (offset 21) of 3 of them needs 24 bytes, 16 left
    (
        struct.pack(">ii", 0, 1) + b"A" + struct.pack(">iiiii", 7, 3, 1, 0, 3) + bytes(16),
        21,
        29,
        "array length",
    ),
]


@pytest.mark.parametrize(
    ("body", "entry_at", "count_at", "what"),
    _HOSTILE_COUNTS,
    ids=["string", "struct", "struct-of-2", "enum", "array-of-doubles"],
)
def test_every_count_is_checked_against_the_bytes_left(body, entry_at, count_at, what):
    with pytest.raises(LogFormatError, match=f"{what} \\d+ at offset {count_at} needs at least") as info:
        read_flight_recorder_log(b"RR" + struct.pack(">h", 1) + body)
    assert info.value.offset == entry_at and f"byte offset {entry_at}" in str(info.value)


def test_empty_structs_draw_on_an_allowance_of_one_struct_per_byte_of_the_file():
    # ten messages, each asking for as many empty structs as there are bytes after its count (allowed
    # one by one): 12 * (9 + 8 + ... + 0) = 540 structs from a 145-byte file. The first message takes 108
    # of the 145; the second, at offset 37 with its count at 45, asks for 96 more than the 37 left.
    raw = _empty_struct_array_log(*(12 * k for k in range(9, -1, -1)))
    assert len(raw) == 145
    with pytest.raises(LogFormatError, match="96 more struct values at offset 45 .* allowance") as info:
        read_flight_recorder_log(raw)
    assert info.value.offset == 37 and info.value.entry_index == 2
    assert info.value.partial.messages == {"A": [[{}] * 108]}


def test_honest_large_arrays_and_empty_structs_still_decode():
    big = {"flags": ("array", "boolean"), "xs": ("array", "double"), "names": ("array", "string")}
    value = {"flags": [k % 3 == 0 for k in range(100_000)], "xs": [0.5 * k for k in range(50_000)]}
    value["names"] = [f"n{k}" for k in range(10_000)]
    for revision in (0, 1):
        w = RRLogWriter(revision)
        w.write("BIG", big, value)
        w.write("MARK", {}, {})  # an empty struct per message: one struct per 8 bytes
        w.write("MARK", {}, {})
        w.write("EMPTIES", ("array", {}), [{}, {}, {}])
        # the last array's count equals the bytes left exactly
        w.write("LAST", ("array", "boolean"), [True] * 1000)
        log = read_flight_recorder_log(w.bytes())
        assert log.complete
        assert log.messages == {
            "BIG": [value],
            "MARK": [{}, {}],
            "EMPTIES": [[{}, {}, {}]],
            "LAST": [[True] * 1000],
        }


class _PathLike:
    def __init__(self, path):
        self.path = path

    def __fspath__(self):
        return self.path


@pytest.mark.parametrize("source", [5, None, 2.5, ["a.log"], {"path": "a.log"}, _PathLike(b"a.log")])
def test_a_source_that_is_neither_a_path_nor_bytes_is_a_parameter_error(source):
    with pytest.raises(ParameterError, match="source must be a str or an os.PathLike .* got ") as info:
        read_flight_recorder_log(source)
    assert type(source).__name__ in str(info.value)


def test_paths_of_every_kind_and_bytes_are_read_and_missing_files_and_folders_are_log_format_errors(tmp_path):
    raw = quickstart_log()
    path = tmp_path / "run.log"
    path.write_bytes(raw)
    expected = read_flight_recorder_log(raw).messages
    for source in (path, str(path), _PathLike(str(path)), bytearray(raw)):
        assert read_flight_recorder_log(source).messages == expected
    for bad, reason in ((tmp_path / "missing.log", "No such file"), (tmp_path, "directory")):
        with pytest.raises(LogFormatError, match=f"{re.escape(str(bad))}: cannot read log file: .*{reason}"):
            read_flight_recorder_log(bad)
