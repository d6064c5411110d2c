"""The bounded extractor (orchestrator/archive.py) and the unpack cache built on it
(orchestrator/fmu_files.py): hostile archives are refused with one line before anything
is written, and no later use of a cache entry reads outside it."""
import os
import stat
import subprocess
import sys
import threading
import zipfile
from pathlib import Path

import pytest

from orchestrator import archive
from orchestrator.fmu_files import MANIFEST, unpack_once
from orchestrator.ssp import SspError, locate

ROOT = Path(__file__).resolve().parents[1]


def _zip(path, members):
    """members: (name, bytes) or (ZipInfo, bytes)."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members:
            z.writestr(name, data)
    return path


def _special(name, mode):
    info = zipfile.ZipInfo(name)
    info.create_system = 3
    info.external_attr = mode << 16
    return info


def _written(root: Path) -> int:
    return sum(f.stat().st_size for f in root.rglob("*") if f.is_file()) if root.exists() else 0


GOOD = [("modelDescription.xml", b"<fmiModelDescription/>"), ("resources/a.txt", b"a" * 100)]


def test_a_good_archive_unpacks_and_is_reused(tmp_path):
    pkg = _zip(tmp_path / "good.fmu", GOOD)
    folder = unpack_once(pkg, tmp_path / "cache")
    assert (folder / "resources/a.txt").read_bytes() == b"a" * 100
    assert unpack_once(pkg, tmp_path / "cache") == folder
    assert stat.S_IMODE((tmp_path / "cache").stat().st_mode) & 0o077 == 0  # created 0700


@pytest.mark.parametrize("name, why", [
    ("/etc/passwd", "absolute"),
    ("../../outside.txt", "'..'"),
    ("resources/../../x", "'..'"),
    ("C:/x.txt", "drive"),
    ("resources\\..\\x", "backslash"),
    ("a//b", "empty component"),
])
def test_traversal_and_absolute_names_are_refused_before_writing(tmp_path, name, why):
    pkg = _zip(tmp_path / "bad.fmu", GOOD + [(name, b"x")])
    with pytest.raises(archive.ArchiveError) as e:
        unpack_once(pkg, tmp_path / "cache")
    msg = str(e.value)
    assert "\n" not in msg and str(pkg) in msg and why in msg
    assert _written(tmp_path / "cache") == 0


@pytest.mark.parametrize("mode, why", [(stat.S_IFLNK | 0o777, "symbolic link"), (stat.S_IFIFO | 0o644, "FIFO"),
                                       (stat.S_IFCHR | 0o644, "device")])
def test_symlink_and_special_file_entries_are_refused(tmp_path, mode, why):
    pkg = _zip(tmp_path / "bad.fmu", GOOD + [(_special("resources/link", mode), b"/dev/zero")])
    with pytest.raises(archive.ArchiveError, match=why):
        unpack_once(pkg, tmp_path / "cache")
    assert _written(tmp_path / "cache") == 0


def test_a_zip_bomb_is_refused_before_anything_is_written(tmp_path):
    """200 MiB of zeros deflate to about 200 kB (ratio ~1000:1): refused from the central
    directory, nothing written."""
    pkg = tmp_path / "bomb.fmu"
    with zipfile.ZipFile(pkg, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in GOOD:
            z.writestr(name, data)
        with z.open("resources/zeros.bin", "w", force_zip64=True) as fh:
            block = bytes(1 << 20)
            for _ in range(200):
                fh.write(block)
    assert pkg.stat().st_size < 1 << 20
    with pytest.raises(archive.ArchiveError, match="zip bomb"):
        unpack_once(pkg, tmp_path / "cache")
    assert _written(tmp_path / "cache") == 0


def test_a_member_lying_about_its_size_writes_no_more_than_it_declares(tmp_path):
    """A header declaring 1 kB in front of 5 MB of data: zipfile stops at the declared
    size, the CRC fails, the archive is refused and the partial copy discarded."""
    pkg = _zip(tmp_path / "liar.fmu", GOOD + [("resources/big.bin", os.urandom(5 << 20))])
    import struct

    data = bytearray(pkg.read_bytes())
    # the declared uncompressed size, in the central directory and the local header
    for sig, off in ((b"PK\x01\x02", 24), (b"PK\x03\x04", 22)):
        pos = -1
        while True:
            pos = data.find(sig, pos + 1)
            if pos < 0:
                break
            n = struct.unpack_from("<H", data, pos + (28 if sig == b"PK\x01\x02" else 26))[0]
            hdr = 46 if sig == b"PK\x01\x02" else 30
            if data[pos + hdr:pos + hdr + n] == b"resources/big.bin":
                struct.pack_into("<I", data, pos + off, 1024)
    pkg.write_bytes(bytes(data))
    assert zipfile.ZipFile(pkg).getinfo("resources/big.bin").file_size == 1024
    with pytest.raises(archive.ArchiveError, match="damaged|more than"):
        unpack_once(pkg, tmp_path / "cache")
    assert _written(tmp_path / "cache") <= 2 * (1024 + 200)


def test_too_many_members_are_refused(tmp_path):
    pkg = _zip(tmp_path / "many.fmu", [(f"resources/f{i}", b"") for i in range(50)])
    with pytest.raises(archive.ArchiveError, match="50 members, at most 10"):
        archive.extract(pkg, tmp_path / "out", archive.Limits(members=10))
    assert not (tmp_path / "out").exists()


def test_two_members_naming_one_file_are_refused(tmp_path):
    pkg = _zip(tmp_path / "dup.fmu", GOOD + [("resources/A.txt", b"b")])
    with pytest.raises(archive.ArchiveError, match="name the same file"):
        unpack_once(pkg, tmp_path / "cache")


def test_a_bad_ssp_is_an_ssp_error_of_one_problem(tmp_path):
    pkg = _zip(tmp_path / "bad.ssp", [("SystemStructure.ssd", b"<x/>"), ("../evil", b"x")])
    with pytest.raises(SspError) as e:
        locate(pkg)
    assert len(e.value.problems) == 1 and "'..'" in e.value.problems[0]


# --- later uses of a cache entry never read outside it ------------------------------------
def _entry(tmp_path):
    pkg = _zip(tmp_path / "good.fmu", GOOD)
    return pkg, unpack_once(pkg, tmp_path / "cache")


def _replace_with_link(folder, target):
    victim = folder / "resources/a.txt"
    victim.unlink()
    victim.symlink_to(target)


def test_a_file_replaced_by_a_link_to_dev_zero_is_not_read(tmp_path, caplog):
    pkg, folder = _entry(tmp_path)
    _replace_with_link(folder, "/dev/zero")
    with caplog.at_level("WARNING"):
        assert unpack_once(pkg, tmp_path / "cache") == folder
    assert "not a regular file" in caplog.text and not (folder / "resources/a.txt").is_symlink()


def test_a_folder_replaced_by_a_link_outside_is_not_followed(tmp_path, caplog):
    pkg, folder = _entry(tmp_path)
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "a.txt").write_bytes(b"a" * 100)  # an existing file outside, same content
    import shutil
    shutil.rmtree(folder / "resources")
    (folder / "resources").symlink_to(outside)
    with caplog.at_level("WARNING"):
        assert unpack_once(pkg, tmp_path / "cache") == folder
    assert "not a plain folder" in caplog.text and not (folder / "resources").is_symlink()


def test_a_fifo_in_place_of_a_file_does_not_hang(tmp_path, caplog):
    pkg, folder = _entry(tmp_path)
    victim = folder / "resources/a.txt"
    victim.unlink()
    os.mkfifo(victim)
    done = []
    t = threading.Thread(target=lambda: done.append(unpack_once(pkg, tmp_path / "cache")), daemon=True)
    with caplog.at_level("WARNING"):
        t.start()
        t.join(10)
    assert done == [folder], "the check hung on a FIFO"
    assert "not a regular file" in caplog.text and victim.read_bytes() == b"a" * 100


def test_a_manifest_naming_a_file_outside_is_not_read(tmp_path, caplog):
    """A tampered manifest naming ../../x or /dev/zero: reported as damaged, never opened."""
    import json
    pkg, folder = _entry(tmp_path)
    m = json.loads((folder / MANIFEST).read_text())
    m["files"]["../../../../../../dev/zero"] = [1, "0" * 64]
    (folder / MANIFEST).write_text(json.dumps(m))
    with caplog.at_level("WARNING"):
        assert unpack_once(pkg, tmp_path / "cache") == folder
    assert "the manifest names" in caplog.text


def test_an_added_file_and_python_bytecode_are_not_trusted(tmp_path, caplog):
    pkg, folder = _entry(tmp_path)
    (folder / "resources/__pycache__").mkdir()
    (folder / "resources/__pycache__/m.cpython-311.pyc").write_bytes(b"injected")
    assert unpack_once(pkg, tmp_path / "cache") == folder
    assert not (folder / "resources/__pycache__").exists()  # deleted: Python writes it again
    (folder / "resources/numpy.py").write_text("raise SystemExit('injected')\n")
    with caplog.at_level("WARNING"):
        assert unpack_once(pkg, tmp_path / "cache") == folder
    assert "resources/numpy.py is not one of the archive's files" in caplog.text
    assert not (folder / "resources/numpy.py").exists()


def test_a_group_writable_cache_is_refused(tmp_path):
    from orchestrator.store import UnsafeDirectory

    pkg = _zip(tmp_path / "good.fmu", GOOD)
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    with pytest.raises(UnsafeDirectory, match="writable by group or others"):
        unpack_once(pkg, shared / "cache")
    shared.chmod(0o775)
    with pytest.raises(UnsafeDirectory, match="writable by group or others"):
        unpack_once(pkg, shared)


def test_orchestrator_alone_edits_no_binary(tmp_path):
    """Without the application's hook (a process that imports only orchestrator), a
    pythonfmu binary is unpacked as it is."""
    code = ("import sys, zipfile; from orchestrator.fmu_files import unpack_once, _HOOKS; "
            "assert not _HOOKS; print(unpack_once(sys.argv[1], sys.argv[2]))")
    pkg = _zip(tmp_path / "p.fmu", GOOD + [("binaries/linux64/p.so", b"\x7fELF not really")])
    out = subprocess.run([sys.executable, "-c", code, str(pkg), str(tmp_path / "c")], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert (Path(out) / "binaries/linux64/p.so").read_bytes() == b"\x7fELF not really"
    assert "fmus" not in subprocess.run([sys.executable, "-c", "import sys, orchestrator.fmu_files, orchestrator.ssp; "
                                         "print(sorted(m for m in sys.modules if m.split('.')[0] == 'fmus'))"],
                                        cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip("[]\n ")
