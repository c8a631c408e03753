import os
import stat

import pytest

from models.files import WriteError, atomic_output, atomic_write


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
