"""Writing files so that an interrupted run never leaves a half-written one."""

import contextlib
import os
import tempfile

__all__ = ["atomic_write", "atomic_output", "WriteError"]


class WriteError(OSError):
    """A file could not be written; says which, and why, in one line."""

    def __str__(self):
        return f"cannot write {self.filename!r}: {self.strerror}"


@contextlib.contextmanager
def atomic_output(path, *, suffix=""):
    """Yield a temporary path in ``path``'s folder for a writer (one that wants a file name,
    such as a simulator's VCD writer); on success it is flushed to disk, given the usual
    permissions (0666 less the umask) and renamed to ``path``; on failure removed.

    Raises
    ------
    WriteError
        The folder is missing or not writable, or the disk is full; ``path`` is untouched.
    """
    path = os.fspath(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=suffix,
                                   dir=os.path.dirname(os.path.abspath(path)))
        os.close(fd)
    except OSError as error:
        raise WriteError(error.errno, error.strerror, path) from None
    try:
        yield tmp
        with open(tmp, "rb") as file:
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


def atomic_write(path, data):
    """Write ``data`` (str or bytes) to ``path`` through :func:`atomic_output`."""
    binary = isinstance(data, bytes)
    with atomic_output(path) as tmp:
        with open(tmp, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) \
                as file:
            file.write(data)
