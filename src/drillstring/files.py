"""Files: reading the files a user names (case, survey: regular files only, of bounded size), and
the durable atomic replacement of a finished file (results store, checkpoints, sweep records)."""
from __future__ import annotations

import os
import stat
from pathlib import Path

from .errors import CaseError

__all__ = ["read_regular_file", "read_text_file", "fsync_dir", "commit_file"]


def read_regular_file(path: Path, what: str, max_bytes: int) -> bytes:
    """The bytes of ``path`` if it is a regular file of at most ``max_bytes``.

    A directory, a FIFO (which would block the read forever), a device such as /dev/zero
    (endless) or an oversized file is refused with a :class:`CaseError` naming ``what``.
    The file is opened non-blocking and checked with fstat on the open descriptor, so a path
    swapped between the check and the read cannot slip through.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise CaseError(what, str(path), f"cannot be read ({exc.strerror})") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise CaseError(what, str(path), "is a directory, not a file")
        if not stat.S_ISREG(st.st_mode):
            kind = "a FIFO (named pipe)" if stat.S_ISFIFO(st.st_mode) else "a device or special file"
            raise CaseError(what, str(path), f"is {kind}, not a regular file")
        if st.st_size > max_bytes:
            raise CaseError(what, str(path), f"is {st.st_size / 2 ** 20:.0f} MiB; at most "
                                             f"{max_bytes / 2 ** 20:.0f} MiB is read")
        chunks, size = [], 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > max_bytes:   # grew while being read
                raise CaseError(what, str(path), f"is larger than {max_bytes / 2 ** 20:.0f} MiB")
            chunks.append(chunk)
        return b"".join(chunks)
    except OSError as exc:
        raise CaseError(what, str(path), f"cannot be read ({exc.strerror})") from None
    finally:
        os.close(fd)



def read_text_file(path: Path, what: str, max_bytes: int) -> str:
    """The text of ``path`` (:func:`read_regular_file`), decoded as UTF-8 with or without a BOM;
    bytes that are not UTF-8 are refused with a :class:`CaseError` naming ``what``."""
    raw = read_regular_file(path, what, max_bytes)   # no FIFO, device or directory
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CaseError(what, str(path), f"is not UTF-8 text ({exc.reason} at byte {exc.start})") from None

def fsync_dir(folder: Path) -> None:
    """fsync a directory so a rename inside it survives a power cut (best effort: some file
    systems refuse to open or sync a directory, and then the rename is as durable as they make it)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def commit_file(tmp: Path, final: Path) -> Path:
    """Atomically replace ``final`` by the finished, closed file ``tmp``: fsync its data, rename
    it (atomic on POSIX) and fsync the folder, so a kill or power cut leaves the old file or the new one."""
    tmp, final = Path(tmp), Path(final)
    fd = os.open(tmp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, final)
    fsync_dir(final.parent)
    return final
