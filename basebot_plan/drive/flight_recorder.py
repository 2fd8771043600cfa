"""RoadRunner FlightRecorder ``.log`` files: their schemas, and a decoder of both revisions.

FlightRecorder ``.log`` layout, checked against the writers' source (repository, path):

- revision 0: acmerobotics/road-runner-ftc ``RoadRunner/src/main/java/com/acmerobotics/roadrunner/ftc/
  LogFile.kt`` (``LogWriter``, ``StructSchema``, ``PrimitiveSchema``, ``EnumSchema``, ``ArraySchema``,
  ``schemaOfClass``) and its byte-exact test ``RoadRunner/src/test/java/com/acmerobotics/roadrunner/ftc/
  LogWriterTest.kt``; the padding bug is road-runner-ftc issue 22 ("ArraySchema writes 4 mysterious empty
  bytes");
- revision 1: acmerobotics/ftc-dashboard ``DashboardCore/src/main/java/com/acmerobotics/dashboard/log/
  LogWriter.kt`` (``VERSION: Short = 1``), ``LogSchemas.kt`` (``EntrySchema.Registry``) and ``LogReader.kt``;
  written by ``FtcDashboard/src/main/java/com/acmerobotics/dashboard/log/FlightRecorder.kt``;
- a reader of both: Mechanical-Advantage/AdvantageScope ``src/hub/dataSources/roadrunnerlog/RRLOGDecoder.ts``.

Every integer is big-endian (``java.nio.ByteBuffer``); a string is an int32 UTF-8 byte count then the bytes::

    file    = "RR" int16 revision (0 or 1), then entries until the end of the file
    entry   = int32 0, string channel name, schema            channel definition (index = count so far)
            | int32 1, int32 channel index, value              message on that channel
    schema  = int32 0, int32 n, n * (string field name, schema)   struct
            | int32 1 int | 2 long | 3 double | 4 string | 5 boolean
            | int32 6, int32 n, n * string constant name           enum (constants in ordinal order)
            | int32 7, schema                                      array of the element schema
    value   = struct: each field's value in the schema's field order; int: int32; long: int64;
              double: float64; string: string; boolean: one byte (0 = false, written 0 or 1);
              enum: int32 ordinal; array: int32 n, then n values

Struct fields are read in the order the schema lists them: revision 0 sorts them by name (a ``TreeMap``),
revision 1 keeps its reflection's order (``associate``, no sorting). Revision 0's quirk: the writer
allocates each definition with ``ArraySchema.encodedSize() = 8 + element`` but ``encode`` writes only the
4-byte tag, and the whole zero-filled buffer is written, so each channel definition is followed by 4 zero
bytes per array schema it contains (nested ones included). Revision 1 sizes arrays as ``4 + element`` and
checks the buffer is full: no padding; tags, entries and values are otherwise the same. A second "RR"
header where an entry would start (entries start with a 0x00 byte) begins a new log (files joined end to
end, as AdvantageScope allows); channel indices restart there.

Bounds on hostile input: time and memory grow with the file's size, whatever its counts say.

- Every count is checked against the bytes left after it before anything is read or allocated: a string
  of n bytes needs n; a struct of n fields at least 8 n (each field's name length and schema tag); an
  enum of n constants 4 n; an array of n elements n max(1, s), where s is the least encoded size of one
  element (0 for a struct without fields, or with only such structs). So no array has more elements
  than the bytes left, even of elements that take no bytes. A count that does not fit is a truncated
  entry, reported at once with the count's byte offset.
- An empty struct takes no bytes, so a file could still ask for an array of them as long as the bytes
  left in every one of many messages. Each struct value (a ``dict``) decoded therefore spends one unit of
  an allowance of as many structs as the file has bytes, and an array of zero-size elements is checked
  against what is left of it before its elements are made. A real log spends bytes on every struct (the
  quickstart's TWO_DEAD_WHEEL_INPUTS: 3 structs in 80 bytes), so it never comes near the allowance.

Every other value takes at least one byte, so a file of N bytes decodes to at most N dicts and N other
values.
"""

from __future__ import annotations

import os
import struct
import warnings
from dataclasses import dataclass
from typing import Any

from .._files import check_path, read_error
from ..errors import LogFormatError

_MAGIC = b"RR"
_SUPPORTED_REVISIONS = (0, 1)
_PRIMITIVES = {1: "int", 2: "long", 3: "double", 4: "string", 5: "boolean"}


@dataclass(frozen=True)
class StructSchema:
    """A struct: named fields, in the order they are stored."""

    fields: tuple[tuple[str, object], ...]


@dataclass(frozen=True)
class EnumSchema:
    """An enum: its constants' names, by ordinal."""

    constants: tuple[str, ...]


@dataclass(frozen=True)
class ArraySchema:
    """An array of one element schema."""

    element: object


def _array_count(schema: object) -> int:
    if isinstance(schema, StructSchema):
        return sum(_array_count(s) for _, s in schema.fields)
    if isinstance(schema, ArraySchema):
        return 1 + _array_count(schema.element)
    return 0


class _Truncated(Exception):
    pass


# Least encoded size (bytes) of a primitive; an enum (its int32 ordinal) and an array (its int32 length,
# it may be empty) take 4.
_LEAST_SIZE = {"int": 4, "long": 8, "double": 8, "string": 4, "boolean": 1}


_FIXED_FORMATS = {"int": "i", "long": "q", "double": "d", "boolean": "B"}


def _fixed_layout(schema: object) -> tuple[str, int, Any] | None:
    """(struct format without the byte order, struct values, build) of a struct made only of fixed-size
    fields, where ``build(flat)`` makes the value (nested dicts, booleans as bool) from the unpacked
    tuple as :meth:`_Reader.value` reads it field by field; ``None`` where a string, enum or array is in
    it. ``build`` is one dict display compiled for the schema (as :func:`collections.namedtuple` compiles
    its class): the field names enter it only as ``repr`` literals."""
    if not isinstance(schema, StructSchema):
        return None
    layout = _fixed_source(schema, [0])
    if layout is None:
        return None
    fmt, structs, source = layout
    return fmt, structs, eval(f"lambda f: {source}", {})  # noqa: S307 -- names are repr() literals


def _fixed_source(schema: StructSchema, next_index: list[int]) -> tuple[str, int, str] | None:
    fmt, structs, items = "", 1, []
    for name, field in schema.fields:
        if isinstance(field, str) and field in _FIXED_FORMATS:
            fmt += _FIXED_FORMATS[field]
            value = f"f[{next_index[0]}]" + (" != 0" if field == "boolean" else "")
            next_index[0] += 1
        elif isinstance(field, StructSchema):
            inner = _fixed_source(field, next_index)
            if inner is None:
                return None
            fmt += inner[0]
            structs += inner[1]
            value = inner[2]
        else:
            return None
        items.append(f"{name!r}: {value}")
    return fmt, structs, "{" + ", ".join(items) + "}"


class _Reader:
    """Big-endian reads over a bytes object; raises _Truncated / ValueError on bad data.

    Holds the file's struct allowance and what it has measured of each struct schema (module doc).
    """

    def __init__(self, data: bytes, offset: int):
        self.data = data
        self.offset = offset
        self.structs_left = len(data)
        # id(schema) -> (schema, least size, structs per value): keeping the schema keeps its id unique
        self._measured: dict[int, tuple[object, int, int]] = {}
        self._fixed: dict[int, tuple[object, struct.Struct, int, Any] | None] = {}

    def left(self) -> int:
        return len(self.data) - self.offset

    def take(self, fmt: str, size: int) -> Any:
        if self.offset + size > len(self.data):
            raise _Truncated(f"needs {size} bytes at offset {self.offset}, the file ends at {len(self.data)}")
        value = struct.unpack_from(fmt, self.data, self.offset)[0]
        self.offset += size
        return value

    def count(self, what: str, least_bytes_each: int) -> int:
        """An int32 count of things that take at least ``least_bytes_each`` bytes, checked to fit."""
        start = self.offset
        n = self.take(">i", 4)
        if n < 0:
            raise ValueError(f"negative {what} {n} at offset {start}")
        if n * least_bytes_each > self.left():
            raise _Truncated(
                f"{what} {n} at offset {start} needs at least {n * least_bytes_each} more bytes, but the "
                f"file ends at {len(self.data)} ({self.left()} bytes left)"
            )
        return n

    def measure(self, schema: object) -> tuple[int, int]:
        """The fewest bytes a value of ``schema`` can take, and how many struct values (dicts) one
        decodes to outside its arrays."""
        if isinstance(schema, str):
            return _LEAST_SIZE[schema], 0
        if not isinstance(schema, StructSchema):
            return 4, 0
        known = self._measured.get(id(schema))
        if known is None:
            parts = [self.measure(s) for _, s in schema.fields]
            known = (schema, sum(p[0] for p in parts), 1 + sum(p[1] for p in parts))
            self._measured[id(schema)] = known
        return known[1], known[2]

    def afford_structs(self, n: int, start: int) -> None:
        """Raise unless ``n`` more struct values fit in the allowance."""
        if n > self.structs_left:
            raise ValueError(
                f"{n} more struct values at offset {start} would exceed the file's allowance of one per "
                f"byte ({len(self.data)}, {self.structs_left} left): a log spends bytes on every struct"
            )

    def string(self) -> str:
        n = self.count("string length", 1)
        raw = self.data[self.offset : self.offset + n]
        self.offset += n
        return raw.decode("utf-8")

    def schema(self, depth: int = 0) -> object:
        if depth > 64:
            raise ValueError("schemas nested deeper than 64 levels")
        tag = self.take(">i", 4)
        if tag == 0:
            n = self.count("struct field count", 8)
            return StructSchema(tuple((self.string(), self.schema(depth + 1)) for _ in range(n)))
        if tag in _PRIMITIVES:
            return _PRIMITIVES[tag]
        if tag == 6:
            n = self.count("enum constant count", 4)
            return EnumSchema(tuple(self.string() for _ in range(n)))
        if tag == 7:
            return ArraySchema(self.schema(depth + 1))
        raise ValueError(f"unknown schema tag {tag} at offset {self.offset - 4}")

    def fixed(self, schema: StructSchema) -> tuple[object, struct.Struct, int, Any] | None:
        """The one-read layout of a struct made only of fixed-size fields (ints, longs, doubles,
        booleans and structs of them), cached: (schema, its Struct, struct values, builder); ``None``
        for a struct with strings, enums or arrays."""
        key = id(schema)
        if key not in self._fixed:
            layout = _fixed_layout(schema)
            self._fixed[key] = (
                None if layout is None else (schema, struct.Struct(">" + layout[0]), *layout[1:])
            )
        return self._fixed[key]

    def value(self, schema: object) -> Any:
        if isinstance(schema, StructSchema):
            fixed = self.fixed(schema)
            if fixed is not None:
                _, layout, structs, build = fixed
                if self.offset + layout.size > len(self.data):
                    end = len(self.data)
                    raise _Truncated(
                        f"needs {layout.size} bytes at offset {self.offset}, the file ends at {end}"
                    )
                self.afford_structs(structs, self.offset)
                self.structs_left -= structs
                flat = layout.unpack_from(self.data, self.offset)
                self.offset += layout.size
                return build(flat)
            self.afford_structs(1, self.offset)
            self.structs_left -= 1
            return {name: self.value(s) for name, s in schema.fields}
        if schema == "double":
            return self.take(">d", 8)
        if schema == "int":
            return self.take(">i", 4)
        if schema == "long":
            return self.take(">q", 8)
        if schema == "boolean":
            return self.take(">B", 1) != 0
        if schema == "string":
            return self.string()
        if isinstance(schema, EnumSchema):
            ordinal = self.take(">i", 4)
            if not 0 <= ordinal < len(schema.constants):
                raise ValueError(f"enum ordinal {ordinal} outside 0..{len(schema.constants) - 1}")
            return schema.constants[ordinal]
        if isinstance(schema, ArraySchema):
            start = self.offset
            least, structs = self.measure(schema.element)
            n = self.count("array length", max(1, least))
            if least == 0:
                self.afford_structs(n * structs, start)
            return [self.value(schema.element) for _ in range(n)]
        raise ValueError(f"unknown schema {schema!r}")


@dataclass(frozen=True)
class FlightRecorderLog:
    """A decoded FlightRecorder log.

    Attributes:
        revision: the file's log revision (0 or 1; the last header's, for joined files).
        schemas: channel name -> schema (:class:`StructSchema`, :class:`EnumSchema`,
            :class:`ArraySchema` or a primitive's name ``"int"``, ``"long"``, ``"double"``, ``"string"``,
            ``"boolean"``).
        messages: channel name -> its messages in file order (struct -> dict, enum -> constant name,
            array -> list, long/int -> int, double -> float).
        error: ``None`` for a complete log, else where and why reading stopped (the messages before it
            are all here).
        source: the file read (``"<bytes>"`` for bytes), or ``""`` for a log made another way; errors
            about the log's contents name it.
    """

    revision: int
    schemas: dict[str, object]
    messages: dict[str, list]
    error: str | None = None
    source: str = ""

    @property
    def complete(self) -> bool:
        """True when the whole file was read."""
        return self.error is None


def read_flight_recorder_log(source: str | os.PathLike | bytes, *, strict: bool = True) -> FlightRecorderLog:
    """Decode a RoadRunner FlightRecorder ``.log`` file (path) or its bytes (format in the module doc).

    Time and memory are bounded by the file's size, whatever its counts say (module doc).

    Args:
        source: a path (str or os.PathLike), or the file's bytes (bytes or bytearray).
        strict: raise on a truncated or corrupt file (default); with False, return what was read before
            the failure with :attr:`FlightRecorderLog.error` set, and warn.

    Raises:
        ParameterError: ``source`` is neither a path nor bytes.
        LogFormatError: the file is missing, a folder or unreadable; not a FlightRecorder log (no "RR"
            magic, unknown revision); or (strict) truncated or corrupt, including a count that cannot fit
            in the bytes left: the error says at which byte offset and entry, and carries the partial log.
    """
    data, name = _log_bytes(source)
    if data[:2] != _MAGIC:
        raise LogFormatError(
            f"{name}: not a FlightRecorder log: expected magic b'RR' and a 16-bit revision, got {data[:4]!r}",
            offset=0,
        )
    schemas: dict[str, object] = {}
    messages: dict[str, list] = {}
    index: list[str] = []
    reader = _Reader(data, 2)
    revision = _header_revision(reader, name)
    entry = 0
    error = None
    while reader.offset < len(data):
        start = reader.offset
        try:
            if data[start : start + 2] == _MAGIC:
                reader.offset += 2
                revision = _header_revision(reader, name)
                index = []
                continue
            _read_entry(reader, revision, index, schemas, messages)
        except LogFormatError:
            raise
        except (_Truncated, ValueError, struct.error, UnicodeDecodeError) as exc:
            kind_text = "truncated" if isinstance(exc, _Truncated) else "corrupt"
            error = f"{name}: {kind_text} log at entry {entry} (byte offset {start}): {exc}"
            partial = FlightRecorderLog(revision, schemas, messages, error, name)
            if strict:
                raise LogFormatError(error, offset=start, entry_index=entry, partial=partial) from exc
            warnings.warn(error, stacklevel=2)
            return partial
        entry += 1
    return FlightRecorderLog(revision, schemas, messages, error, name)


def _log_bytes(source: object) -> tuple[bytes, str]:
    """The log's bytes and the name its errors give it: the file's path, or ``"<bytes>"``."""
    if isinstance(source, bytes | bytearray):
        return bytes(source), "<bytes>"
    path = check_path(source, "source", or_else="the log's bytes (bytes or bytearray)")
    try:
        return path.read_bytes(), str(path)
    except (OSError, ValueError) as exc:
        raise LogFormatError(f"{path}: cannot read log file: {read_error(exc)}") from exc


def _read_entry(
    reader: _Reader, revision: int, index: list[str], schemas: dict[str, object], messages: dict[str, list]
) -> None:
    """Read one entry at the reader's offset: a channel definition (type 0), added to ``index``,
    ``schemas`` and ``messages``, or a message (type 1), appended to its channel's ``messages``.

    Raises:
        _Truncated, ValueError, struct.error, UnicodeDecodeError: a truncated or corrupt entry.
    """
    kind = reader.take(">i", 4)
    if kind == 0:
        channel = reader.string()
        schema = reader.schema()
        if revision == 0:
            padding = 4 * _array_count(schema)
            if reader.take(f">{padding}s", padding) != bytes(padding):
                raise ValueError(
                    f"expected {padding} zero bytes of revision-0 padding after the definition of {channel!r}"
                )
        index.append(channel)
        schemas[channel] = schema
        messages.setdefault(channel, [])
    elif kind == 1:
        channel_index = reader.take(">i", 4)
        if not 0 <= channel_index < len(index):
            raise ValueError(
                f"message on channel index {channel_index}, but only {len(index)} channels are defined"
            )
        channel = index[channel_index]
        messages[channel].append(reader.value(schemas[channel]))
    else:
        raise ValueError(f"unknown entry type {kind}")


def _header_revision(reader: _Reader, name: str) -> int:
    start = reader.offset
    try:
        revision = reader.take(">h", 2)
    except _Truncated as exc:
        raise LogFormatError(f"{name}: truncated log header at byte offset {start}", offset=start) from exc
    if revision not in _SUPPORTED_REVISIONS:
        raise LogFormatError(
            f"{name}: unsupported FlightRecorder log revision {revision} at byte offset "
            f"{start}; expected one of {_SUPPORTED_REVISIONS}",
            offset=start,
        )
    return revision
