import os
import threading
import stat

import pytest

from tangent_unit.models.files import (WriteError, atomic_output, atomic_write, atomic_write_many,
                                       output_directory)


def test_writes_text_and_bytes_with_normal_permissions(tmp_path):
    atomic_write(tmp_path / "a.txt", "hello\n")
    atomic_write(tmp_path / "b.bin", b"\x00\x01")
    assert (tmp_path / "a.txt").read_text() == "hello\n"
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o666 & ~umask


def test_failure_leaves_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "keep.txt"
    target.write_text("old")
    with pytest.raises(TypeError):
        atomic_write(target, 12345)
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]


def test_missing_folder_names_the_target(tmp_path):
    target = tmp_path / "no" / "such" / "file.txt"
    with pytest.raises(WriteError, match=r"^cannot write '.*/no/such/file\.txt': "
                                         r"No such file or directory$"):
        atomic_write(target, "x")


def test_target_is_a_directory(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(WriteError, match=r"^cannot write '.*/d': Is a directory$"):
        atomic_write(tmp_path / "d", "x")
    assert [p.name for p in tmp_path.iterdir()] == ["d"]


def test_atomic_output_renames_on_success_and_cleans_up_on_failure(tmp_path):
    with atomic_output(tmp_path / "w.vcd", suffix=".vcd") as tmp:
        assert tmp.endswith(".vcd") and not (tmp_path / "w.vcd").exists()
        with open(tmp, "w") as file:
            file.write("$end\n")
    assert (tmp_path / "w.vcd").read_text() == "$end\n"
    with pytest.raises(RuntimeError):
        with atomic_output(tmp_path / "x.vcd") as tmp:
            raise RuntimeError("simulation failed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.vcd"]


# -- what the target is: a symlink, a hard link, a special file, a file with its own mode ----

def test_a_symlink_stays_a_link_and_its_target_is_written(tmp_path):
    real = tmp_path / "real.hex"
    real.write_text("old")
    link = tmp_path / "link.hex"
    link.symlink_to("real.hex")
    atomic_write(link, "new")
    assert link.is_symlink() and os.readlink(link) == "real.hex"
    assert real.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.hex", "real.hex"]


def test_a_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.hex"
    link.symlink_to("made.hex")
    atomic_write(link, "new")
    assert link.is_symlink() and (tmp_path / "made.hex").read_text() == "new"


def test_a_hard_link_keeps_its_identity(tmp_path):
    first = tmp_path / "a.hex"
    first.write_text("old old old")
    os.link(first, tmp_path / "b.hex")
    inode = first.stat().st_ino
    atomic_write(first, "new")
    assert first.stat().st_ino == inode and first.stat().st_nlink == 2
    assert (tmp_path / "b.hex").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.hex", "b.hex"]


def test_a_hard_link_is_untouched_when_the_writer_fails(tmp_path):
    first = tmp_path / "a.hex"
    first.write_text("old")
    os.link(first, tmp_path / "b.hex")
    with pytest.raises(RuntimeError):
        with atomic_output(first) as tmp:
            with open(tmp, "w") as file:
                file.write("half")
            raise RuntimeError("generation failed")
    assert (tmp_path / "b.hex").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.hex", "b.hex"]


def test_a_regular_file_keeps_its_mode(tmp_path):
    target = tmp_path / "rom.hex"
    target.write_text("old")
    target.chmod(0o640)
    atomic_write(target, "new")
    assert stat.S_IMODE(target.stat().st_mode) == 0o640 and target.read_text() == "new"


def test_a_character_device_is_written_through_not_replaced(tmp_path):
    # Root makes its own null device: a faulty writer run as root would otherwise replace the
    # machine's /dev/null with a file. Other users cannot replace /dev/null, so they use it.
    if os.geteuid() == 0:
        device = tmp_path / "null"
        os.mknod(device, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    else:
        device = os.devnull
    before = os.stat(device)
    atomic_write(device, "discarded")
    after = os.stat(device)
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_a_fifo_is_written_through(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()), daemon=True)
    reader.start()
    atomic_write(fifo, "through the pipe")
    reader.join(timeout=10)
    assert got == ["through the pipe"]
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_keyboard_interrupt_leaves_no_temporary(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with atomic_output(tmp_path / "w.vcd", suffix=".vcd") as tmp:
            with open(tmp, "w") as file:
                file.write("$end\n")
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_a_symlink_loop_fails_in_one_line(tmp_path):
    loop = tmp_path / "loop"
    loop.symlink_to("loop")
    with pytest.raises(WriteError, match=r"^cannot write '.*/loop': Too many levels of "
                                         r"symbolic links$"):
        atomic_write(loop, "x")
    assert loop.is_symlink()


def test_atomic_write_many_writes_every_file(tmp_path):
    atomic_write_many({tmp_path / "a.v": "module", tmp_path / "b.hex": b"\x01"})
    assert (tmp_path / "a.v").read_text() == "module" and (tmp_path / "b.hex").read_bytes() == b"\x01"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.v", "b.hex"]


def test_atomic_write_many_is_all_or_nothing_before_the_renames(tmp_path):
    (tmp_path / "a.v").write_text("old a")
    (tmp_path / "b.hex").write_text("old b")
    with pytest.raises(TypeError):
        atomic_write_many({tmp_path / "a.v": "new a", tmp_path / "b.hex": 12345})
    assert (tmp_path / "a.v").read_text() == "old a" and (tmp_path / "b.hex").read_text() == "old b"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.v", "b.hex"]


def test_atomic_write_many_refuses_a_directory_before_writing(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(WriteError, match=r"^cannot write '.*/d': Is a directory$"):
        atomic_write_many({tmp_path / "a.v": "new", tmp_path / "d": "x"})
    assert [p.name for p in tmp_path.iterdir()] == ["d"]


def test_output_directory_removes_what_it_made_on_failure(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with output_directory(tmp_path / "a" / "b"):
            assert (tmp_path / "a" / "b").is_dir()
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "a").mkdir()
    with pytest.raises(RuntimeError):
        with output_directory(tmp_path / "a" / "b"):
            raise RuntimeError
    assert [p.name for p in tmp_path.iterdir()] == ["a"] and not any((tmp_path / "a").iterdir())
    with output_directory(tmp_path / "a" / "b"):
        pass
    assert (tmp_path / "a" / "b").is_dir()
