"""Writing files so that an interrupted run never leaves a half-written one."""

import os
import tempfile

__all__ = ["atomic_write", "WriteError"]


class WriteError(OSError):
    """A file could not be written; says which, and why, in one line."""

    def __str__(self):
        return f"cannot write {self.filename!r}: {self.strerror}"


def atomic_write(path, data):
    """Write ``data`` (str or bytes) to ``path`` through a temporary file in the same folder,
    flushed to disk, and a rename. The file gets the usual permissions (0666 less the umask).

    Raises
    ------
    WriteError
        The folder is missing or not writable, or the disk is full; ``path`` is untouched.
    """
    path = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(path))
    binary = isinstance(data, bytes)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=directory)
    except OSError as error:
        raise WriteError(error.errno, error.strerror, path) from None
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) \
                as file:
            file.write(data)
            file.flush()
            os.fsync(file.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as error:
        os.unlink(tmp)
        raise WriteError(error.errno, error.strerror, path) from None
    except BaseException:
        os.unlink(tmp)
        raise
