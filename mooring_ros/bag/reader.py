"""Reading rosbag2 MCAP bags as a stream, a truncated or damaged one included.

:func:`read_messages` yields every message decoded by :mod:`.codec` (no rclpy) from the bag's
own schemas, or by the ``decode`` a caller passes (the ROS layer: rclpy's classes).
"""
from __future__ import annotations

import os
import struct
from pathlib import Path
from typing import Callable

from . import codec
from .errors import BagError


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
                  skip_bad_chunks: bool = False, report: ReadReport | None = None,
                  decode: Callable[[str, str, bytes], object] | str | None = None):
    """Yield (topic, type name, log time ns, deserialised message), in file order.

    ``decode(type, schema text, data)`` makes the message (default :func:`codec.decode`, the
    bag's own schema; ``raw``: the CDR bytes themselves).

    Reads the records as a stream (decompressing chunks as they come), so a bag cut short by a
    crash is read up to its last complete chunk (``report.truncated`` says so). Chunk CRCs are
    checked: a chunk that does not match stops the read with a :class:`BagError` naming it, or
    with ``skip_bad_chunks`` is skipped and counted in ``report.bad_chunks``.
    """
    from mcap.records import Channel, Message, Schema
    schemas, channels = {}, {}
    decode = codec.decode if decode is None else decode
    report = report if report is not None else ReadReport()
    for r in _records(bag, skip_bad_chunks, report):
        if isinstance(r, Schema):
            schemas[r.id] = (r.name, r.data.decode(errors="replace"))
        elif isinstance(r, Channel):
            channels[r.id] = (r.topic, *schemas.get(r.schema_id, ("", "")))
        elif isinstance(r, Message):
            if r.channel_id not in channels:
                raise BagError(f"bag: {str(report.file)!r}: a message on channel {r.channel_id} "
                               "comes before (or without) its channel record")
            topic, typ, text = channels[r.channel_id]
            if topics is not None and topic not in topics:
                continue
            try:
                msg = r.data if decode == "raw" else decode(typ, text, r.data)
            except BagError:
                raise
            except Exception as exc:   # CDR that does not match its type (rclpy: RMWError)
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
            except (McapError, EOFError, ValueError, OSError, MemoryError,
                    struct.error) as exc:
                # struct.error: the mcap reader unpacking a record header or the closing magic
                # from fewer bytes than it needs (a file cut inside them)
                what = str(exc) or type(exc).__name__
                report.truncated = ("it ends inside a record" if "EndOfFile" in
                                    type(exc).__name__ or isinstance(exc, (EOFError,
                                                                           struct.error))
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
