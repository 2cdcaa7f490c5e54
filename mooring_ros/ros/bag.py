"""rosbag2-compatible MCAP bags: a directory with ``metadata.yaml`` and ``<name>_0.mcap``.

The MCAP file uses the ``ros2`` profile, ``cdr`` message encoding and ``ros2msg`` schemas, in
zstd-compressed chunks, so ``ros2 bag play``, Foxglove and PlotJuggler open it. Messages are
serialised by rclpy; schemas are generated from the message classes' introspection (the PyPI
ROS wheels ship no .msg files).

Nothing is lost: the writer flushes a chunk at least every ``flush_period`` seconds and rewrites
``metadata.yaml`` then, so after a ``kill -9`` everything up to the last flush is in complete,
CRC-checked chunks. Such a file has no summary section: read it with a streaming MCAP reader
(``mcap.reader.make_reader(f).iter_messages()`` on a non-seekable stream, which
:func:`read_messages` does), or rewrite it whole with ``mcap recover`` / ``rerun mcap``.
"""
from __future__ import annotations

import importlib
import os
import time
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer
from rclpy.serialization import deserialize_message, serialize_message

from ..core.schema import MooringInputError

_PRIMITIVES = {"boolean": "bool", "octet": "byte", "double": "float64", "float": "float32",
               "char": "uint8", "wchar": "uint16"}


class BagError(MooringInputError, OSError):
    """A bag cannot be written or read."""


SEA_ATTACHMENT = "sea_state.json"
RECORD_ATTACHMENT = "wave_record.csv"


def type_name(cls) -> str:
    """'geometry_msgs/msg/WrenchStamped' of a message class or instance."""
    cls = cls if isinstance(cls, type) else type(cls)
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


def msg_class(name: str):
    """The rclpy message class of 'pkg/msg/Type' (or 'pkg/Type')."""
    parts = name.split("/")
    pkg, typ = parts[0], parts[-1]
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), typ)
    except (ImportError, AttributeError) as exc:
        raise BagError(f"unknown message type {name!r}") from exc


def _field_type(t: str) -> tuple[str, str | None]:
    """IDL-ish field type -> (ros2msg type text, nested 'pkg/Type' or None)."""
    suffix = ""
    if t.startswith("sequence<"):
        inner = t[len("sequence<"):-1]
        if "," in inner:
            inner, bound = [s.strip() for s in inner.split(",")]
            suffix = f"[<={bound}]"
        else:
            suffix = "[]"
        t = inner
    elif t.endswith("]") and "[" in t:
        t, n = t[:-1].split("[")
        suffix = f"[{n}]"
    if t.startswith("string<"):
        return f"string<={t[7:-1]}{suffix}", None
    if "/" in t:
        return t + suffix, t
    return _PRIMITIVES.get(t, t) + suffix, None


def msgdef(cls) -> str:
    """ros2msg schema text: the type's fields, then every nested type under 'MSG: pkg/Type'."""
    def fields(c):
        lines, deps = [], []
        for name, t in c.get_fields_and_field_types().items():
            text, nested = _field_type(t)
            lines.append(f"{text} {name}")
            if nested:
                deps.append(nested)
        return "\n".join(lines), deps

    main, todo = fields(cls)
    seen, parts = set(), [main]
    while todo:
        dep = todo.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text, more = fields(msg_class(dep))
        parts.append("=" * 80 + f"\nMSG: {dep}\n{text}")
        todo.extend(more)
    return "\n".join(parts) + "\n"


class BagWriter:
    """Write messages to a rosbag2 MCAP directory; errors raise :class:`BagError`."""

    def __init__(self, path: str | Path, flush_period: float = 1.0,
                 chunk_size: int = 512 * 1024, label: str = "record_path"):
        self.dir = Path(path)
        if self.dir.exists() and (not self.dir.is_dir() or any(self.dir.iterdir())):
            raise BagError(f"{label}: {str(self.dir)!r} exists and is not an empty directory")
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            self.file = self.dir / f"{self.dir.name}_0.mcap"
            self._f = open(self.file, "wb")
        except OSError as exc:
            raise BagError(f"{label}: cannot write {str(self.dir)!r}: "
                           f"{exc.strerror or exc}") from None
        self._w = Writer(self._f, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._w.start(profile="ros2", library="mooring_ros")
        self.schemas: dict[str, int] = {}
        self.channels: dict[str, tuple[int, str]] = {}
        self.counts: dict[str, int] = {}
        self.first = self.last = None
        self.flush_period = flush_period
        self._last_flush = time.monotonic()
        self.closed = False
        self._write_metadata()

    def _channel(self, topic: str, typ: str) -> int:
        if topic in self.channels:
            cid, known = self.channels[topic]
            if known != typ:
                raise BagError(f"topic {topic}: type {typ} after {known}")
            return cid
        if typ not in self.schemas:
            self.schemas[typ] = self._w.register_schema(
                name=typ, encoding="ros2msg", data=msgdef(msg_class(typ)).encode())
        cid = self._w.register_channel(topic=topic, message_encoding="cdr",
                                       schema_id=self.schemas[typ],
                                       metadata={"offered_qos_profiles": ""})
        self.channels[topic] = (cid, typ)
        self.counts[topic] = 0
        return cid

    def write(self, topic: str, msg, t_ns: int) -> None:
        self.write_raw(topic, type_name(msg), serialize_message(msg), t_ns)

    def write_raw(self, topic: str, typ: str, data: bytes, t_ns: int) -> None:
        if self.closed:
            return
        cid = self._channel(topic, typ)
        try:
            self._w.add_message(channel_id=cid, log_time=int(t_ns), publish_time=int(t_ns),
                                data=data, sequence=self.counts[topic])
        except OSError as exc:
            raise BagError(f"recording to {str(self.file)!r} failed: {exc.strerror or exc}") \
                from None
        self.counts[topic] += 1
        self.first = t_ns if self.first is None else min(self.first, t_ns)
        self.last = t_ns if self.last is None else max(self.last, t_ns)
        if time.monotonic() - self._last_flush > self.flush_period:
            self.flush()

    def add_config(self, data: bytes) -> None:
        """Attach the mooring config, so that the bag replays without --config."""
        self._w.add_attachment(create_time=time.time_ns(), log_time=self.first or 0,
                               name="mooring_config.yaml", media_type="application/yaml",
                               data=data)

    def add_attachment(self, name: str, data: bytes, media_type: str) -> None:
        self._w.add_attachment(create_time=time.time_ns(), log_time=self.first or 0, name=name,
                               media_type=media_type, data=data)

    def add_sea(self, sea, cfg) -> None:
        """Attach the sea state (every wave component, the current; ``sea_state.json``) and,
        for a sea from an elevation record, the record itself (``wave_record.csv``)."""
        import json
        self.add_attachment(SEA_ATTACHMENT, json.dumps(sea.describe()).encode(),
                            "application/json")
        w = cfg.environment.waves
        if w.type == "record":
            rows = "".join(f"{t:.17g},{e:.17g}\n" for t, e in zip(*w.record))
            self.add_attachment(RECORD_ATTACHMENT, ("time,elevation\n" + rows).encode(),
                                "text/csv")

    def flush(self) -> None:
        try:
            self._w.flush()
            self._f.flush()
            os.fsync(self._f.fileno())
            self._write_metadata()
        except OSError as exc:
            raise BagError(f"recording to {str(self.file)!r} failed: {exc.strerror or exc}") \
                from None
        self._last_flush = time.monotonic()

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        try:
            self._w.finish()
            self._f.close()
        finally:
            self._write_metadata()

    def _write_metadata(self) -> None:
        first = self.first or 0
        dur = (self.last - self.first) if self.first is not None else 0
        total = sum(self.counts.values())
        info = {"rosbag2_bagfile_information": {
            "version": 9, "storage_identifier": "mcap",
            "duration": {"nanoseconds": dur},
            "starting_time": {"nanoseconds_since_epoch": first},
            "message_count": total,
            "topics_with_message_count": [
                {"topic_metadata": {"name": t, "type": typ, "serialization_format": "cdr",
                                    "offered_qos_profiles": "", "type_description_hash": ""},
                 "message_count": self.counts[t]}
                for t, (_, typ) in self.channels.items()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.file.name],
            "files": [{"path": self.file.name,
                       "starting_time": {"nanoseconds_since_epoch": first},
                       "duration": {"nanoseconds": dur}, "message_count": total}],
            "custom_data": {}, "ros_distro": "jazzy"}}
        tmp = self.dir / "metadata.yaml.tmp"
        tmp.write_text(yaml.safe_dump(info, sort_keys=False))
        os.replace(tmp, self.dir / "metadata.yaml")


def mcap_file(bag: str | Path) -> Path:
    p = Path(bag)
    if p.is_file():
        return p
    files = sorted(p.glob("*.mcap"))
    if not files:
        raise BagError(f"bag: no .mcap file in {str(p)!r}")
    return files[0]


class ReadReport:
    """What a read of a bag got through: bytes, messages, skipped chunks, where it stopped."""

    def __init__(self):
        self.file: Path | None = None
        self.size = 0            # file size, bytes
        self.read = 0            # bytes read up to the last complete record
        self.messages = 0
        self.chunks = 0
        self.bad_chunks: list[str] = []
        self.truncated = ""      # why reading stopped before the end ('' = read to the end)

    def warnings(self) -> list[str]:
        out = []
        if self.bad_chunks:
            out.append(f"skipped {len(self.bad_chunks)} of {self.chunks} chunks with a bad CRC "
                       f"({'; '.join(self.bad_chunks)}); their messages are missing")
        if self.truncated:
            share = 100 * self.read / max(self.size, 1)
            out.append(f"{str(self.file)!r} is truncated ({self.truncated}): read its first "
                       f"{self.read} of {self.size} bytes ({share:.1f} %), {self.messages} "
                       "messages; the rest is lost")
        return out


def read_messages(bag: str | Path, topics: list[str] | None = None,
                  skip_bad_chunks: bool = False, report: ReadReport | None = None):
    """Yield (topic, type name, log time ns, deserialised message), in file order.

    Reads the records as a stream (decompressing chunks as they come), so a bag cut short by a
    crash is read up to its last complete chunk (``report.truncated`` says so). Chunk CRCs are
    checked: a chunk that does not match stops the read with a :class:`BagError` naming it, or
    with ``skip_bad_chunks`` is skipped and counted in ``report.bad_chunks``.
    """
    from mcap.records import Channel, Message, Schema
    schemas, channels, classes = {}, {}, {}
    report = report if report is not None else ReadReport()
    for r in _records(bag, skip_bad_chunks, report):
        if isinstance(r, Schema):
            schemas[r.id] = r.name
        elif isinstance(r, Channel):
            channels[r.id] = (r.topic, schemas.get(r.schema_id, ""))
        elif isinstance(r, Message):
            if r.channel_id not in channels:
                raise BagError(f"bag: {str(report.file)!r}: a message on channel {r.channel_id} "
                               "comes before (or without) its channel record")
            topic, typ = channels[r.channel_id]
            if topics is not None and topic not in topics:
                continue
            if typ not in classes:
                classes[typ] = msg_class(typ)
            try:
                msg = deserialize_message(r.data, classes[typ])
            except Exception as exc:   # rclpy raises its RMWError (not exported) on bad CDR
                raise BagError(f"bag: {str(report.file)!r}: message {r.sequence} on {topic} "
                               f"(log time {r.log_time} ns) does not decode as {typ}: "
                               f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}"
                               ) from None
            report.messages += 1
            yield topic, typ, r.log_time, msg


_MAGIC = b"\x89MCAP0\r\n"


def _records(bag, skip_bad_chunks: bool = False, report: ReadReport | None = None):
    """Every record of the bag's MCAP file, chunks opened and CRC-checked (see read_messages)."""
    from mcap.exceptions import McapError
    from mcap.records import Chunk, DataEnd, Footer
    from mcap.stream_reader import StreamReader, breakup_chunk
    report = report if report is not None else ReadReport()
    path = mcap_file(bag)
    report.file = path
    try:
        f = open(path, "rb")
        report.size = os.fstat(f.fileno()).st_size
    except OSError as exc:
        raise BagError(f"bag: cannot read {str(path)!r}: {exc.strerror or exc}") from None
    with f:
        head = f.read(len(_MAGIC))
        if not head:
            raise BagError(f"bag: {str(path)!r} is empty (0 bytes): nothing was recorded")
        if head != _MAGIC:
            raise BagError(f"bag: {str(path)!r} is not an MCAP file (it does not start with "
                           f"the MCAP magic; first bytes {head!r})")
        if report.size == len(_MAGIC):
            raise BagError(f"bag: {str(path)!r} holds only the MCAP magic (8 bytes), no "
                           "records: the recording was never written")
        f.seek(0)
        reader = StreamReader(f, skip_magic=False, emit_chunks=True)
        records = reader.records
        ended = False
        while True:
            try:
                r = next(records)
            except StopIteration:
                break
            except (McapError, EOFError, ValueError, OSError, MemoryError) as exc:
                what = str(exc) or type(exc).__name__
                report.truncated = ("it ends inside a record" if "EndOfFile" in
                                    type(exc).__name__ or isinstance(exc, EOFError)
                                    else f"unreadable record after byte {report.read}: {what}")
                break
            report.read = f.tell()
            if isinstance(r, (DataEnd, Footer)):
                ended = True
            if isinstance(r, Chunk):
                report.chunks += 1
                try:
                    inner = breakup_chunk(r, validate_crc=True)
                except Exception as exc:   # CRCValidationError, zstd errors, bad inner records
                    where = (f"chunk {report.chunks} (log times {r.message_start_time} to "
                             f"{r.message_end_time} ns, ending at byte {report.read}): "
                             f"{exc if str(exc) else type(exc).__name__}")
                    if not skip_bad_chunks:
                        raise BagError(f"bag: {str(path)!r}: {where}; the bag is corrupt "
                                       "(--skip-bad-chunks reads the rest)") from None
                    report.bad_chunks.append(f"chunk {report.chunks}")
                    continue
                yield from inner
            else:
                yield r
        if not ended and not report.truncated:
            report.truncated = "no data end or footer record: the recorder did not finish it"


def topics_of(bag) -> dict[str, str]:
    """{topic: type} of every channel in the bag (in the chunks that are readable: the
    message pass, :func:`read_messages`, is the one that reports bad chunks)."""
    from mcap.records import Channel, Schema
    schemas, topics = {}, {}
    for r in _records(bag, skip_bad_chunks=True):
        if isinstance(r, Schema):
            schemas[r.id] = r.name
        elif isinstance(r, Channel):
            topics[r.topic] = schemas.get(r.schema_id, "")
    return topics


def read_attachment(bag, name: str) -> bytes | None:
    from mcap.records import Attachment
    for r in _records(bag, skip_bad_chunks=True):
        if isinstance(r, Attachment) and r.name == name:
            return r.data
    return None
