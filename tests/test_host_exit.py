"""A process that ran our FMUs ends normally, and nothing in the project ends its caller.

pythonfmu 0.7.0's export library writes into freed heap memory at process exit, from the
destructor onLibraryUnload in its fini array (docs/fmi-tools.md, "Why our FMUs once
aborted at exit"): with numba in use about one `fmpy.simulate_fmu` process in two aborted
("corrupted double-linked list", exit 134; measured 4 of 8 for an arm FMU). Our build drops
that destructor from the registry binary's fini array (fmus/export_binary.py). The full
count over every FMU kind and three hosts is scripts/host_safety.py; here the ELF edit
(exact, on the real registry binary), the binary our FMUs carry, a few runs, and the CLI
called twice in one process."""
import shutil
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmus import export_binary as eb
from uvmms import cli

ROOT = Path(__file__).resolve().parents[1]


def _registry():
    return eb.registry_binary().read_bytes()


def test_edit_drops_only_the_exit_destructor():
    """pythonfmu 0.7.0's binary: two fini slots, the C++ runtime's __do_global_dtors_aux and
    onLibraryUnload (last); the edit shortens DT_FINI_ARRAYSZ from 16 to 8 bytes and
    changes nothing else (one byte of the file), and a second edit is a no-op."""
    src = _registry()
    before = eb.read_fini_array(src)
    assert before.size == 16 and [s.names for s in before.slots] == [("__do_global_dtors_aux",), (eb.DROPPED,)]
    edited, changed = eb.drop_fini_function(src, "registry")
    after = eb.read_fini_array(edited)
    assert changed and after.size == 8
    assert [(s.names, s.live) for s in after.slots] == [(("__do_global_dtors_aux",), True), ((eb.DROPPED,), False)]
    assert len(edited) == len(src) and sum(a != b for a, b in zip(src, edited)) == 1
    assert eb.is_edited(edited) and not eb.is_edited(src)
    assert eb.drop_fini_function(edited, "edited") == (edited, False)  # already edited: unchanged
    by_demangled, _ = eb.drop_fini_function(src, "registry", symbol="(anonymous namespace)::onLibraryUnload()")
    assert by_demangled == edited


def test_state_edits_keep_the_instance_and_return_fmi2error():
    """The two further edits of the registry binary: handle_py_exception jumps from after
    its log flush to PyErr_Fetch (5 bytes: jmp rel32), so an exception no longer drops the
    slave's class, instance and message-list references that the destructor drops again;
    fmi2SetFMUstate's and fmi2DeSerializeFMUstate's fatal_error catch logs and returns
    fmi2Error (4 immediates: 4 -> 3). Nothing else changes; each edit is idempotent."""
    src = eb.drop_fini_function(_registry(), "registry")[0]
    assert not eb.instance_kept(src) and not eb.state_errors_edited(src)
    kept, changed = eb.keep_instance_on_exception(src, "registry")
    assert changed and eb.instance_kept(kept) and not eb.state_errors_edited(kept)
    assert sum(a != b for a, b in zip(src, kept)) <= 5 and len(kept) == len(src)
    assert eb.keep_instance_on_exception(kept, "kept") == (kept, False)
    both, changed = eb.errors_not_fatal(kept, "kept")
    assert changed and eb.state_errors_edited(both) and eb.instance_kept(both)
    assert [i for i, (a, b) in enumerate(zip(kept, both)) if a != b].__len__() == 4
    assert eb.errors_not_fatal(both, "both") == (both, False)
    assert eb.export_binary().read_bytes() == both  # what our FMUs carry


def test_state_edits_refuse_binaries_of_another_shape():
    """A binary whose handle_py_exception or state catch blocks are not pythonfmu 0.7.0's
    (here: the log-flush call or the fmi2Fatal immediates altered) is refused by name."""
    src = eb.drop_fini_function(_registry(), "registry")[0]
    addr, size = eb._symbols_with_size(src, "x")[eb.HANDLER]
    off = eb._file_offset(src, addr, "x", size)
    broken = bytearray(src)
    at = src.index(eb._FLUSH, off, off + size)
    broken[at] = 0x90
    with pytest.raises(eb.ExportBinaryError, match="handle_py_exception: expected the log flush"):
        eb.keep_instance_on_exception(bytes(broken), "broken.so")
    logged, returned = eb._status_sites(src, "x", "fmi2SetFMUstate")
    broken = bytearray(src)
    struct.pack_into("<I", broken, logged[eb.FMI2_FATAL][0], 2)
    with pytest.raises(eb.ExportBinaryError, match="broken.so.*fmi2SetFMUstate.cold: expected one fmi2Fatal"):
        eb.errors_not_fatal(bytes(broken), "broken.so")


def test_edit_moves_later_slots_down():
    """The same binary with its two fini slots swapped (onLibraryUnload first): the edit
    moves __do_global_dtors_aux down into slot 0 and yields exactly the bytes of the
    last-slot case."""
    src = _registry()
    fa = eb.read_fini_array(src)
    swapped = bytearray(src)
    for slot, other in zip(fa.slots, fa.slots[::-1]):
        struct.pack_into("<q", swapped, slot.rela_offset + 16, other.target)  # r_addend
    swapped = bytes(swapped)
    assert [s.names for s in eb.read_fini_array(swapped).slots] == [(eb.DROPPED,), ("__do_global_dtors_aux",)]
    edited, changed = eb.drop_fini_function(swapped, "swapped")
    assert changed and edited == eb.drop_fini_function(src, "registry")[0]


def test_edit_refuses_binaries_of_another_shape():
    src = _registry()
    with pytest.raises(eb.ExportBinaryError, match=r"^lib\.so: not an ELF file"):
        eb.drop_fini_function(b"MZ" + src[2:], "lib.so")
    with pytest.raises(eb.ExportBinaryError, match=r"^lib\.so: program or section headers lie outside"):
        eb.drop_fini_function(src[:4096], "lib.so")
    with pytest.raises(eb.ExportBinaryError, match=r"^lib\.so: no \.fini_array slot runs nosuch"):
        eb.drop_fini_function(src, "lib.so", symbol="nosuch")
    stripped = bytearray(src)  # the .symtab section header made a null section: a stripped binary
    shoff, shentsize, shnum = struct.unpack_from("<Q", src, 40)[0], 64, struct.unpack_from("<H", src, 60)[0]
    for i in range(shnum):
        if struct.unpack_from("<I", src, shoff + i * shentsize + 4)[0] == eb.SHT_SYMTAB:
            struct.pack_into("<I", stripped, shoff + i * shentsize + 4, 0)
    with pytest.raises(eb.ExportBinaryError, match=r"^lib\.so: no \.symtab"):
        eb.drop_fini_function(bytes(stripped), "lib.so")


@pytest.mark.skipif(shutil.which("readelf") is None, reason="binutils' readelf not installed")
def test_readelf_reads_the_edit(tmp_path):
    """An independent reader (binutils) sees DT_FINI_ARRAYSZ 8 and the relocations unchanged."""
    lib = tmp_path / "edited.so"
    lib.write_bytes(eb.drop_fini_function(_registry(), "registry")[0])
    dyn = subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True, check=True).stdout
    assert any("(FINI_ARRAYSZ)" in ln and ln.split()[-2:] == ["8", "(bytes)"] for ln in dyn.splitlines()), dyn
    rel = subprocess.run(["readelf", "-rW", str(lib)], capture_output=True, text=True, check=True).stdout
    slots = [ln.split() for ln in rel.splitlines() if ln.lstrip("0").startswith(("44250 ", "44258 "))]
    assert [(s[2], s[-1]) for s in slots] == [("R_X86_64_RELATIVE", "17000"), ("R_X86_64_RELATIVE", "16f30")]


@pytest.mark.integration
def test_fmus_carry_the_edited_registry_binary(paper_fmus):
    for name, path in paper_fmus.items():
        with zipfile.ZipFile(path) as z:
            bins = [n for n in z.namelist() if n.startswith("binaries/linux64/") and not n.endswith("/")]
            assert len(bins) == 1 and z.read(bins[0]) == eb.export_binary().read_bytes(), name
            assert eb.is_edited(z.read(bins[0]), bins[0])


def test_a_foreign_pythonfmu_binary_is_edited_in_the_copy_we_load(paper_fmus, tmp_path):
    """A pythonfmu 0.7.0 FMU that carries the registry binary as shipped (any user's plain
    pythonfmu FMU) is edited when our hosts unpack it, so it cannot abort our process at
    exit; the unpacked copy still passes its integrity check when used again."""
    from orchestrator.fmu_files import unpack_once

    foreign = tmp_path / "foreign.fmu"
    with zipfile.ZipFile(paper_fmus["arm1"]) as zin, zipfile.ZipFile(foreign, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename.startswith("binaries/linux64/") and item.filename.endswith(".so"):
                data = eb.registry_binary().read_bytes()
                so = item.filename
            zout.writestr(item, data)
    assert not eb.is_edited(zipfile.ZipFile(foreign).read(so), so)
    folder = unpack_once(foreign, tmp_path / "unpacked")
    assert eb.is_edited((folder / so).read_bytes(), so)
    assert unpack_once(foreign, tmp_path / "unpacked") == folder  # verified, not unpacked again


@pytest.mark.integration
def test_fmpy_processes_exit_normally(paper_fmus):
    """3 runs of an arm FMU in plain fmpy, each a fresh process: exit 0. With the unedited
    library about half of such runs aborted (4 of 8 measured), so three passing with the
    fault present has a chance of about 1/8: a smoke test; the binary checks above are the
    deterministic guard, and scripts/host_safety.py the 50-run count of every kind."""
    code = "import sys, fmpy; r = fmpy.simulate_fmu(sys.argv[1], stop_time=0.05, output_interval=1e-3); print(len(r))"
    for _ in range(3):
        p = subprocess.run([sys.executable, "-c", code, str(paper_fmus["arm1"])], capture_output=True, text=True,
                           timeout=120)
        assert p.returncode == 0, (p.returncode, p.stderr[-500:])
        assert p.stdout.strip() == "51"  # 0.05 s at 1 ms steps: 51 rows


@pytest.mark.integration
def test_cli_main_returns_twice_in_one_process(tmp_path):
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert cli.main(["run", "scenarios/paper_6_5.yaml", "--stop", "0.2", "--out", str(out), "--quiet"]) == 0
        assert len(list(out.glob("*/signals.csv"))) == 1


def test_no_process_exit_in_the_project():
    needle = "os." + "_exit"
    hits = [str(f.relative_to(ROOT)) for d in ("uvmms", "uvmms_physics", "uvmms_control", "orchestrator", "fmus",
                                               "tests", "scripts", "bench")
            for f in (ROOT / d).rglob("*.py") if needle in f.read_text()]
    assert hits == []
