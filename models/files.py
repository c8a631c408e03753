"""Writing files so that an interrupted run never leaves a half-written one.

What a write does depends on what the target is:

- a new file, or a regular file with one link: the data go to a temporary file in the same
  folder, which is flushed to disk, given the target's mode (a new file: 0666 less the
  umask) and renamed over it, so the target holds the old data or the new, never a part;
- a symlink: the same for the file it points to (created if missing); the link stays a link;
- a regular file with several hard links: the data go to a temporary file first, then are
  copied into the target in place, so every name keeps sharing the one file. A failure while
  the data are made leaves the target untouched; only a failure during that last copy (a full
  disk, a kill) can leave it part-written: the price of keeping the link;
- anything else that is not a directory (``/dev/null``, a FIFO, a character device): written
  through directly, as a shell's ``>`` does; it is never replaced by a file.

On any failure, KeyboardInterrupt and other exits included, the temporary file is removed.

:func:`atomic_write_many` writes a set of files that belong together (the Verilog export):
every temporary file is complete before the first rename, so a failure while the data are
made or written leaves the old set as it was. The renames that follow are one per file, not
one atomic step: a crash between them (power loss, SIGKILL) can leave a mixed set.
"""

import contextlib
import errno
import os
import shutil
import stat
import tempfile

__all__ = ["atomic_write", "atomic_write_many", "atomic_output", "output_directory", "WriteError",
           "check_writable", "check_output_folder"]


class WriteError(OSError):
    """A file could not be written; says which, and why, in one line."""

    def __str__(self):
        return f"cannot write {self.filename!r}: {self.strerror}"


def _write_error(error, path):
    return WriteError(error.errno, error.strerror, path)


def _umask():
    umask = os.umask(0)
    os.umask(umask)
    return umask


class _Target:
    """One file to write: where the data land, and how (see the module's docstring)."""

    def __init__(self, path, suffix):
        self.path = os.fspath(path)         # as the caller named it, for messages
        self.suffix = suffix
        self.tmp = None
        try:
            st = os.stat(self.path)         # follows symlinks; ELOOP for a loop
        except FileNotFoundError:
            st = None
        except OSError as error:
            raise _write_error(error, self.path) from None
        if st is not None and stat.S_ISDIR(st.st_mode):
            raise WriteError(errno.EISDIR, os.strerror(errno.EISDIR), self.path)
        #: The file the data end up in: a symlink's target, else the path itself.
        self.real = os.path.realpath(self.path) if os.path.islink(self.path) else self.path
        self.stat = st
        if st is None or (stat.S_ISREG(st.st_mode) and st.st_nlink == 1):
            self.mode = "replace"
        elif stat.S_ISREG(st.st_mode):
            self.mode = "in place"
        else:
            self.mode = "through"

    def prepare(self):
        """The path a writer should write to: a fresh temporary file, or the target itself
        where it is written through."""
        if self.mode == "through":
            return self.path
        try:
            fd, self.tmp = tempfile.mkstemp(prefix=".tmp-", suffix=self.suffix,
                                            dir=os.path.dirname(os.path.abspath(self.real)))
            os.close(fd)
        except OSError as error:
            self.discard()
            raise _write_error(error, self.path) from None
        return self.tmp

    def finish(self):
        """Flush the temporary file and give it its final mode, ready to commit."""
        if self.mode != "replace":
            return
        try:
            with open(self.tmp, "rb") as file:
                os.fsync(file.fileno())
            if self.stat is None:
                os.chmod(self.tmp, 0o666 & ~_umask())
            else:
                os.chmod(self.tmp, stat.S_IMODE(self.stat.st_mode))
                if (self.stat.st_uid, self.stat.st_gid) != (os.geteuid(), os.getegid()):
                    # Only root may give a file away; anyone else's rewrite is theirs, as
                    # with any editor that saves by renaming.
                    with contextlib.suppress(PermissionError):
                        os.chown(self.tmp, self.stat.st_uid, self.stat.st_gid)
        except OSError as error:
            raise _write_error(error, self.path) from None

    def commit(self):
        """Put the data in place: rename, or copy into the hard-linked file."""
        try:
            if self.mode == "replace":
                os.replace(self.tmp, self.real)
                self.tmp = None
            elif self.mode == "in place":
                with open(self.tmp, "rb") as source, open(self.real, "r+b") as target:
                    shutil.copyfileobj(source, target)
                    target.truncate()
                    target.flush()
                    os.fsync(target.fileno())
                self.discard()
        except OSError as error:
            raise _write_error(error, self.path) from None

    def discard(self):
        """Remove the temporary file, if there is one."""
        tmp, self.tmp = self.tmp, None
        if tmp is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)


@contextlib.contextmanager
def atomic_output(path, *, suffix=""):
    """Yield a path for a writer (one that wants a file name, such as a simulator's VCD
    writer) to write ``path``'s new contents to; on success they are put in place as the
    module's docstring says, on failure the temporary file is removed.

    The yielded path is a temporary file in the target's folder, or the target itself where
    it is not a regular file (``/dev/null``, a FIFO).

    Raises
    ------
    WriteError
        The target is a directory, the folder is missing or not writable, or the disk is
        full; a regular file at ``path`` is untouched.
    """
    target = _Target(path, suffix)
    try:
        yield target.prepare()
        target.finish()
        target.commit()
    except OSError as error:
        target.discard()
        if isinstance(error, WriteError):
            raise
        raise _write_error(error, target.path) from None
    finally:
        target.discard()


def check_writable(path):
    """Refuse now, before any work, a ``path`` that :func:`atomic_write` could not write (a
    folder there, its folder missing or not writable): the same preparation, undone.

    Raises
    ------
    WriteError
    """
    target = _Target(path, "")
    try:
        target.prepare()
    except OSError as error:
        if isinstance(error, WriteError):
            raise
        raise _write_error(error, target.path) from None
    finally:
        target.discard()


def check_output_folder(path):
    """Refuse now, before any work, a folder ``path`` that :func:`output_directory` could not
    make: a file there or in place of a parent, or the nearest existing parent not writable.

    Raises
    ------
    WriteError
    """
    given = os.fspath(path)
    path = parent = os.path.abspath(given)
    while not os.path.lexists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise WriteError(errno.ENOTDIR, "it is a file, not a folder" if parent == path else
                         f"{parent!r} is a file, not a folder", given)
    try:
        with tempfile.TemporaryFile(dir=parent):
            pass
    except OSError as error:
        raise _write_error(error, given) from None


def _write(path, data):
    binary = isinstance(data, bytes)
    with open(path, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) \
            as file:
        file.write(data)


def atomic_write(path, data):
    """Write ``data`` (str or bytes) to ``path`` through :func:`atomic_output`."""
    with atomic_output(path) as tmp:
        _write(tmp, data)


def atomic_write_many(files):
    """Write several files, each ``path -> data`` (str or bytes), all or nothing as far as a
    file system allows: every temporary file is written and flushed first, then all are put
    in place (see the module's docstring for what that does and does not promise).

    Raises
    ------
    WriteError
        Naming the first file that could not be written; where that happened before the
        renames (a full disk, a missing folder), no file was changed.
    """
    targets = [(_Target(path, ""), data) for path, data in files.items()]
    current = None
    try:
        for target, data in targets:
            current = target
            if target.mode != "through":        # written through only once all are made
                _write(target.prepare(), data)
                target.finish()
        for target, data in targets:
            current = target
            if target.mode == "through":
                _write(target.path, data)
            else:
                target.commit()
    except WriteError:
        raise
    except OSError as error:
        raise _write_error(error, current.path) from None
    finally:
        for target, _ in targets:
            target.discard()


@contextlib.contextmanager
def output_directory(path):
    """Make the folder ``path`` and its missing parents for the block's output; if the block
    fails (KeyboardInterrupt included), remove again those it made that are still empty, so
    a failed run leaves no empty folder behind. A folder that existed is left as it was.

    Raises
    ------
    WriteError
        A folder could not be made.
    """
    check_output_folder(path)
    path = os.path.abspath(os.fspath(path))
    missing = []
    parent = path
    while not os.path.lexists(parent):
        missing.append(parent)
        parent = os.path.dirname(parent)
    try:
        try:
            os.makedirs(path, exist_ok=True)
        except OSError as error:
            raise _write_error(error, error.filename or path) from None
        yield path
    except BaseException:
        for folder in missing:                  # innermost first
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        raise
