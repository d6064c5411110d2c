"""The Linux binary of our FMUs: pythonfmu's own export library, its faulty exit destructor dropped
(and two faults on its exception path mended: see ``keep_instance_on_exception`` and
``errors_not_fatal`` below).

Every pythonfmu FMU carries ``libpythonfmu-export.so`` from the pythonfmu package
(``pythonfmu/resources/binaries/linux64/``). In 0.7.0 that library has, besides the C++
runtime's entry, a second function in its ``.fini_array``: ``(anonymous
namespace)::onLibraryUnload()``, which at process exit writes into a static
``std::shared_ptr`` that exit() has already destroyed (docs/fmi-tools.md, "Why our FMUs
once aborted at exit"). The dynamic loader runs the ``DT_FINI_ARRAY`` entries from the last
to the first, ``DT_FINI_ARRAYSZ / 8`` of them; this module edits a copy of the binary so
that ``onLibraryUnload`` is no longer among them:

* the ``.fini_array`` slots are filled at load time by ``R_X86_64_RELATIVE`` relocations
  (``.rela.dyn``); the slot whose target is the symbol ``onLibraryUnload`` (``.symtab``) is
  found by name;
* if it is the last slot, ``DT_FINI_ARRAYSZ`` (in ``.dynamic``) is decremented by 8; if not,
  the later slots' relocations (and the values the file keeps in the slots) move down one,
  the dropped target goes into the last slot, and ``DT_FINI_ARRAYSZ`` is decremented: the
  loader runs the remaining functions in their original order, never the dropped one;
* nothing else changes: no code, no symbol, no size; the section headers still describe
  the 16-byte ``.fini_array`` (the loader reads only ``.dynamic``). An edited binary is
  recognised by the dropped function sitting in a slot past ``DT_FINI_ARRAYSZ``, so editing
  it again reports "already edited" and changes nothing.

A binary of another shape (not an x86-64 ELF64 shared library, no fini array, slots not
filled by relative relocations, no symbol table, no ``onLibraryUnload``) is refused with an
``ExportBinaryError`` naming the file and what was expected. The edited bytes are cached
under ``<user cache>/export-binary/<sha256 of the registry binary>/``; ``library_key()``
(that hash and the edit's version) is part of every FMU's digest. Windows DLLs are left as
pythonfmu ships them.
"""
from __future__ import annotations

import functools
import hashlib
import os
import re
import struct
from dataclasses import dataclass
from pathlib import Path

import pythonfmu

PLATFORM = "linux64"  # the FMI binaries folder the edited library goes into
NAME = "libpythonfmu-export.so"
EDIT_VERSION = 3  # part of library_key(): bump when the edits change (3: state refusals are fmi2Error)
DROPPED = "_ZN12_GLOBAL__N_115onLibraryUnloadEv"  # (anonymous namespace)::onLibraryUnload()

# ELF constants (System V gABI; x86-64 psABI)
_EHDR = struct.Struct("<16sHHIQQQIHHHHHH")
_PHDR = struct.Struct("<IIQQQQQQ")
_SHDR = struct.Struct("<IIQQQQIIQQ")
_DYN = struct.Struct("<qQ")
_RELA = struct.Struct("<QQq")
_SYM = struct.Struct("<IBBHQQ")
_ADDR = struct.Struct("<Q")
ET_DYN, EM_X86_64 = 3, 62
PT_LOAD, PT_DYNAMIC = 1, 2
SHT_SYMTAB, SHT_DYNSYM, SHT_FINI_ARRAY = 2, 11, 15
DT_NULL, DT_RELA, DT_RELASZ, DT_RELAENT, DT_FINI_ARRAY, DT_FINI_ARRAYSZ = 0, 7, 8, 9, 26, 28
R_X86_64_RELATIVE = 8


class ExportBinaryError(ValueError):
    """The binary is not the pythonfmu export library this edit expects (names file and reason)."""


def demangle(name: str) -> str:
    """The readable form of simple Itanium-mangled function names without parameters
    (``_ZN12_GLOBAL__N_115onLibraryUnloadEv`` -> ``(anonymous namespace)::onLibraryUnload()``);
    any other name is returned as it is."""
    if not (name.startswith("_Z") and name.endswith("v")):
        return name
    body, parts = name[2:-1], []
    nested = body.startswith("N") and body.endswith("E")
    if nested:
        body = body[1:-1]
    while body:
        digits = len(body) - len(body.lstrip("0123456789"))
        if digits == 0:
            return name
        n = int(body[:digits])
        ident, body = body[digits:digits + n], body[digits + n:]
        if len(ident) != n:
            return name
        parts.append("(anonymous namespace)" if ident.startswith("_GLOBAL__N") else ident)
    if not parts or (len(parts) > 1 and not nested):
        return name
    return "::".join(parts) + "()"


@dataclass(frozen=True)
class Slot:
    """One .fini_array slot: its address, the relocation filling it, its target."""

    index: int
    address: int
    rela_offset: int  # file offset of its R_X86_64_RELATIVE entry
    target: int  # the relocation's addend: the function's address
    names: tuple[str, ...]  # symbols at that address
    live: bool  # within DT_FINI_ARRAYSZ: run by the loader


@dataclass(frozen=True)
class FiniArray:
    address: int
    size_offset: int  # file offset of DT_FINI_ARRAYSZ's value in .dynamic
    size: int  # DT_FINI_ARRAYSZ in bytes
    slots: tuple[Slot, ...]

    def slot_of(self, symbol: str) -> list[Slot]:
        return [s for s in self.slots if symbol in s.names or symbol in map(demangle, s.names)]


def _fail(name, what):
    raise ExportBinaryError(f"{name}: {what}")


def read_fini_array(data: bytes, name: str = "<bytes>") -> FiniArray:
    """The fini array of an x86-64 ELF64 shared library, every slot with its target."""
    if len(data) < _EHDR.size or data[:4] != b"\x7fELF":
        _fail(name, "not an ELF file (expected pythonfmu's libpythonfmu-export.so)")
    ident, e_type, machine, _, _, phoff, shoff, _, _, phentsize, phnum, shentsize, shnum, _ = _EHDR.unpack_from(data)
    if ident[4] != 2 or ident[5] != 1 or e_type != ET_DYN or machine != EM_X86_64:
        _fail(name, f"expected an x86-64 little-endian ELF64 shared library (class {ident[4]}, data {ident[5]}, "
                    f"type {e_type}, machine {machine})")
    if phentsize != _PHDR.size or (shnum and shentsize != _SHDR.size):
        _fail(name, f"unexpected header entry sizes (program {phentsize}, section {shentsize})")
    try:
        phdrs = [_PHDR.unpack_from(data, phoff + i * phentsize) for i in range(phnum)]
        shdrs = [_SHDR.unpack_from(data, shoff + i * shentsize) for i in range(shnum)]
    except struct.error:
        _fail(name, "program or section headers lie outside the file (truncated?)")
    dyn = [p for p in phdrs if p[0] == PT_DYNAMIC]
    if len(dyn) != 1:
        _fail(name, f"expected one PT_DYNAMIC program header, found {len(dyn)}")
    tags, at = {}, {}
    for k in range(dyn[0][5] // _DYN.size):
        pos = dyn[0][2] + k * _DYN.size
        tag, val = _DYN.unpack_from(data, pos)
        if tag == DT_NULL:
            break
        if tag in tags:
            continue
        tags[tag], at[tag] = val, pos + 8
    for tag, what in ((DT_FINI_ARRAY, "DT_FINI_ARRAY"), (DT_FINI_ARRAYSZ, "DT_FINI_ARRAYSZ"), (DT_RELA, "DT_RELA"),
                      (DT_RELASZ, "DT_RELASZ")):
        if tag not in tags:
            _fail(name, f"no {what} in .dynamic (expected a fini array filled by RELA relocations)")
    if tags.get(DT_RELAENT, _RELA.size) != _RELA.size:
        _fail(name, f"DT_RELAENT is {tags[DT_RELAENT]}, expected {_RELA.size}")
    fini, size = tags[DT_FINI_ARRAY], tags[DT_FINI_ARRAYSZ]
    if size % 8:
        _fail(name, f"DT_FINI_ARRAYSZ is {size}, expected a multiple of 8")
    # the section holding the array gives its full extent (slots past DT_FINI_ARRAYSZ included)
    extent = next((s[5] for s in shdrs if s[1] == SHT_FINI_ARRAY and s[3] == fini), size)
    rela = _file_offset(data, tags[DT_RELA], name, tags[DT_RELASZ])
    relocs = {}
    for k in range(tags[DT_RELASZ] // _RELA.size):
        r_offset, r_info, addend = _RELA.unpack_from(data, rela + k * _RELA.size)
        if fini <= r_offset < fini + extent:
            relocs.setdefault(r_offset, []).append((rela + k * _RELA.size, r_info & 0xFFFFFFFF, addend))
    symbols = _function_symbols(data, shdrs, name)
    slots = []
    for i in range(extent // 8):
        addr = fini + 8 * i
        rs = relocs.get(addr, [])
        if len(rs) != 1 or rs[0][1] != R_X86_64_RELATIVE:
            _fail(name, f".fini_array slot {i} at {addr:#x} has {len(rs)} relocations "
                        f"(types {[r[1] for r in rs]}), expected one R_X86_64_RELATIVE")
        slots.append(Slot(i, addr, rs[0][0], rs[0][2], tuple(symbols.get(rs[0][2], ())), 8 * i < size))
    return FiniArray(fini, at[DT_FINI_ARRAYSZ], size, tuple(slots))


def _function_symbols(data, shdrs, name) -> dict[int, list[str]]:
    tables = [s for s in shdrs if s[1] in (SHT_SYMTAB, SHT_DYNSYM)]
    if not any(s[1] == SHT_SYMTAB for s in tables):
        _fail(name, "no .symtab (a stripped binary): cannot find the fini functions by name")
    out: dict[int, list[str]] = {}
    for _, _, _, _, off, size, link, _, _, entsize in tables:
        if entsize != _SYM.size or link >= len(shdrs):
            _fail(name, f"symbol table with entry size {entsize}, expected {_SYM.size}")
        stroff = shdrs[link][4]
        for k in range(size // entsize):
            st_name, info, _, shndx, value, _ = _SYM.unpack_from(data, off + k * entsize)
            if info & 0xF == 2 and shndx != 0:  # STT_FUNC, defined
                end = data.index(b"\0", stroff + st_name)
                out.setdefault(value, []).append(data[stroff + st_name:end].decode("ascii", "replace"))
    return out


def drop_fini_function(data: bytes, name: str = "<bytes>", symbol: str = DROPPED) -> tuple[bytes, bool]:
    """``data`` with ``symbol`` (mangled or demangled) no longer run from its fini array;
    returns (bytes, changed): changed is False if it was dropped already."""
    fa = read_fini_array(data, name)
    hits = fa.slot_of(symbol)
    live = [s for s in hits if s.live]
    if not hits:
        present = ", ".join(f"{s.index}: {'/'.join(map(demangle, s.names)) or hex(s.target)}" for s in fa.slots)
        _fail(name, f"no .fini_array slot runs {demangle(symbol)} (slots {present}): not the expected "
                    "pythonfmu 0.7.0 export library")
    if not live:
        return data, False  # already edited: the function sits past DT_FINI_ARRAYSZ
    if len(live) > 1:
        _fail(name, f"{demangle(symbol)} is in {len(live)} live .fini_array slots, expected one")
    out = bytearray(data)
    n, k = fa.size // 8, live[0].index
    order = [s.target for s in fa.slots[:n]]
    order = order[:k] + order[k + 1:] + [order[k]]  # later slots down one, the dropped one last
    for slot, target in zip(fa.slots[k:n], order[k:]):
        struct.pack_into("<q", out, slot.rela_offset + 16, target)  # r_addend
        _ADDR.pack_into(out, _file_offset(data, slot.address, name), target)  # the value the file keeps
    _ADDR.pack_into(out, fa.size_offset, fa.size - 8)
    return bytes(out), True


# -- handle_py_exception: the instance is not destroyed by an exception ------------------------
# pythonfmu 0.7.0's ``PySlaveInstance::handle_py_exception`` (PySlaveInstance.cpp), called
# whenever a Python call of the slave raised, starts with ``cleanPyObject()``: it flushes the
# log, empties the string buffers and drops one reference each to the slave's class
# (``pClass_``), instance (``pInstance_``) and message list (``pMessages_``) without setting
# the pointers to null. The instance's destructor calls ``cleanPyObject()`` again at
# fmi2FreeInstance: the same three references are dropped twice, freed objects are
# touched, and the host crashes, at once or at exit (measured: 1 to 2 runs in 8). The edit
# keeps the log flush (``clearLogBuffer()``, a call) and jumps over the rest of the inlined
# cleanPyObject, to where the exception is fetched (``PyErr_Fetch``): the instance lives
# on with its references intact and is released once, by its destructor. Found by bytes in
# the function (``.symtab``): the call ``mov %r13,%rdi; call clearLogBuffer`` right after
# ``PyErr_Occurred``'s test, and the three ``lea`` that load PyErr_Fetch's arguments; the
# edit writes ``jmp rel32`` after the call, nothing else.
HANDLER = "_ZNK15PySlaveInstance19handle_py_exceptionERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEE16PyGILState_STATE"
_FLUSH = b"\x4c\x89\xef\xe8"  # mov %r13,%rdi; call rel32 (clearLogBuffer)
_FETCH_ARGS = bytes.fromhex("488d742430" "488d542438" "488d7c2428")  # lea 0x30/0x38/0x28(%rsp) -> rsi/rdx/rdi


def _handler_sites(data: bytes, name: str) -> tuple[int, int, bytes]:
    """(file offset after the log flush's call, file offset of PyErr_Fetch's arguments, the
    bytes between) in handle_py_exception."""
    syms = _symbols_with_size(data, name)
    if HANDLER not in syms:
        _fail(name, "no PySlaveInstance::handle_py_exception in .symtab: not pythonfmu 0.7.0's export library")
    addr, size = syms[HANDLER]
    base = _file_offset(data, addr, name, size)
    code = data[base:base + size]
    flush = [m.start() for m in re.finditer(re.escape(_FLUSH), code)]
    fetch = [m.start() for m in re.finditer(re.escape(_FETCH_ARGS), code)]
    if not flush or len(fetch) != 1 or flush[0] > fetch[0]:
        _fail(name, f"handle_py_exception: expected the log flush call before one PyErr_Fetch argument load, "
                    f"found {len(flush)} and {len(fetch)}: not pythonfmu 0.7.0's library")
    after_call = flush[0] + len(_FLUSH) + 4
    return base + after_call, base + fetch[0], code[after_call:fetch[0]]


def _jump(src: int, dst: int) -> bytes:
    return b"\xe9" + struct.pack("<i", dst - (src + 5))


def keep_instance_on_exception(data: bytes, name: str = "<bytes>") -> tuple[bytes, bool]:
    """``data`` with handle_py_exception no longer dropping the slave's references;
    (bytes, changed)."""
    start, fetch, between = _handler_sites(data, name)
    jump = _jump(start, fetch)
    if between.startswith(jump):
        return data, False  # edited already
    if len(between) < len(jump) or b"\xe8" not in between:  # the inlined cleanPyObject has its calls
        _fail(name, "handle_py_exception: the code between the log flush and PyErr_Fetch is not the inlined "
                    "cleanPyObject of pythonfmu 0.7.0")
    out = bytearray(data)
    out[start:start + len(jump)] = jump
    return bytes(out), True


def instance_kept(data: bytes, name: str = "<bytes>") -> bool:
    """Whether handle_py_exception jumps over the reference drops."""
    start, fetch, between = _handler_sites(data, name)
    return between.startswith(_jump(start, fetch))


# -- fmi2SetFMUstate / fmi2DeSerializeFMUstate: a refused state is fmi2Error, not fmi2Fatal ----
# pythonfmu 0.7.0 returns fmi2OK from both whatever the slave's Python returns; only an
# exception reaches the host, and that as fmi2Fatal (fmi2.cpp: the catch of
# pythonfmu::fatal_error does ``logger->log(fmi2Fatal, what); return fmi2Fatal;``). With the
# instance kept alive (above), a refused buffer leaves the FMU usable, which is fmi2Error's
# meaning (FMI 2.0.4, 2.1.3). The edit makes that catch log and return fmi2Error (3) in
# these two functions only: in each one's cold part (``<function>.cold``, where GCC put the
# catch blocks) the one ``mov $4,%esi`` (the status logged) and the one ``mov $4,%eax``
# followed by a jump back into the function (the status returned) become ``$3``.
STATE_FUNCTIONS = ("fmi2SetFMUstate", "fmi2DeSerializeFMUstate")
_LOG_STATUS = b"\xbe"  # mov imm32,%esi
_RET_STATUS = b"\xb8"  # mov imm32,%eax (followed by e9 rel32: jmp back)
FMI2_ERROR, FMI2_FATAL = 3, 4


def _symbols_with_size(data: bytes, name: str) -> dict[str, tuple[int, int]]:
    """name -> (address, size) of the defined functions of the .symtab."""
    _, _, _, _, _, _, shoff, _, _, _, _, shentsize, shnum, _ = _EHDR.unpack_from(data)
    shdrs = [_SHDR.unpack_from(data, shoff + i * shentsize) for i in range(shnum)]
    out = {}
    for _, stype, _, _, off, size, link, _, _, entsize in shdrs:
        if stype != SHT_SYMTAB or entsize != _SYM.size:
            continue
        stroff = shdrs[link][4]
        for k in range(size // entsize):
            st_name, info, _, shndx, value, st_size = _SYM.unpack_from(data, off + k * entsize)
            if info & 0xF == 2 and shndx != 0:
                end = data.index(b"\0", stroff + st_name)
                out[data[stroff + st_name:end].decode("ascii", "replace")] = (value, st_size)
    if not out:
        _fail(name, "no .symtab (a stripped binary): cannot find the functions to edit by name")
    return out


def _status_sites(data: bytes, name: str, function: str) -> tuple[dict, dict]:
    """File offsets of the status immediates (logged, returned) in ``function``'s catch
    blocks that hold fmi2Fatal and fmi2Error."""
    syms = _symbols_with_size(data, name)
    if function not in syms or f"{function}.cold" not in syms:
        _fail(name, f"no {function} or {function}.cold in .symtab: not the expected pythonfmu 0.7.0 export library")
    hot, hot_size = syms[function]
    cold, cold_size = syms[f"{function}.cold"]
    base = _file_offset(data, cold, name, cold_size)
    code = data[base:base + cold_size]
    logged, returned = {FMI2_FATAL: [], FMI2_ERROR: []}, {FMI2_FATAL: [], FMI2_ERROR: []}
    for i in range(len(code) - 4):
        imm = struct.unpack_from("<I", code, i + 1)[0]
        if imm not in (FMI2_FATAL, FMI2_ERROR):
            continue
        if code[i:i + 1] == _LOG_STATUS:
            logged[imm].append(base + i + 1)
        elif code[i:i + 1] == _RET_STATUS and code[i + 5:i + 6] == b"\xe9" and i + 10 <= len(code):
            target = cold + i + 10 + struct.unpack_from("<i", code, i + 6)[0]
            if hot <= target < hot + hot_size:
                returned[imm].append(base + i + 1)
    return logged, returned


def errors_not_fatal(data: bytes, name: str = "<bytes>") -> tuple[bytes, bool]:
    """``data`` with fmi2SetFMUstate and fmi2DeSerializeFMUstate returning (and logging)
    fmi2Error where pythonfmu 0.7.0 returns fmi2Fatal; (bytes, changed)."""
    out, changed = bytearray(data), False
    for function in STATE_FUNCTIONS:
        logged, returned = _status_sites(data, name, function)
        counts = [len(logged[FMI2_FATAL]), len(returned[FMI2_FATAL]), len(logged[FMI2_ERROR]), len(returned[FMI2_ERROR])]
        if counts == [0, 0, 2, 2]:
            continue  # edited already
        if counts != [1, 1, 1, 1]:
            _fail(name, f"{function}.cold: expected one fmi2Fatal and one fmi2Error catch block (log and return), "
                        f"found {counts[0]}/{counts[1]} and {counts[2]}/{counts[3]}: not pythonfmu 0.7.0's library")
        for off in logged[FMI2_FATAL] + returned[FMI2_FATAL]:
            struct.pack_into("<I", out, off, FMI2_ERROR)
        changed = True
    return bytes(out), changed


def state_errors_edited(data: bytes, name: str = "<bytes>") -> bool:
    """Whether both state functions return fmi2Error from their fatal_error catch."""
    for function in STATE_FUNCTIONS:
        logged, returned = _status_sites(data, name, function)
        if logged[FMI2_FATAL] or returned[FMI2_FATAL]:
            return False
    return True


def edit_if_faulty(path: str | Path) -> bool:
    """Edit, in place, an FMU binary that is pythonfmu 0.7.0's export library with its
    exit destructor still live (any pythonfmu 0.7.0 FMU, ours or a user's, unpacked by a
    host of ours); True if it was edited. Any other binary (another exporter's, or one
    already edited) is left alone."""
    path = Path(path)
    try:
        edited, changed = drop_fini_function(path.read_bytes(), str(path))
    except ExportBinaryError:
        return False  # not pythonfmu's export library
    if changed:
        path.write_bytes(edited)
    return changed


UNPACK_HOOK = f"pythonfmu-0.7.0-exit-destructor-edit{EDIT_VERSION}"  # the hook's name (orchestrator.fmu_files)


def unpack_hook(folder: Path, names: list[str]) -> list[str]:
    """The edit as an unpack hook (``orchestrator.fmu_files.register_unpack_hook``): every
    Linux binary of an unpacked FMU that is pythonfmu 0.7.0's export library with its exit
    destructor still live is edited in the copy; returns the names edited. Registered by
    the application (uvmms_cosim) so that a user's pythonfmu FMU cannot abort our process
    at exit; the orchestrator alone edits nothing."""
    return [n for n in names if n.startswith(f"binaries/{PLATFORM}/") and n.endswith(".so")
            and edit_if_faulty(Path(folder) / n)]


def _file_offset(data, addr, name, size=8) -> int:
    """Where the ``size`` bytes at load address ``addr`` are in the file (a PT_LOAD segment)."""
    _, _, _, _, _, phoff, _, _, _, phentsize, phnum, _, _, _ = _EHDR.unpack_from(data)
    for i in range(phnum):
        ptype, _, off, vaddr, _, filesz, _, _ = _PHDR.unpack_from(data, phoff + i * phentsize)
        if ptype == PT_LOAD and vaddr <= addr and addr + size <= vaddr + filesz:
            return off + addr - vaddr
    _fail(name, f"address {addr:#x} is not in a loaded segment")


def is_edited(data: bytes, name: str = "<bytes>") -> bool:
    """Whether a binary is pythonfmu's export library with onLibraryUnload dropped."""
    hits = read_fini_array(data, name).slot_of(DROPPED)
    return bool(hits) and not any(s.live for s in hits)


def registry_binary() -> Path:
    """pythonfmu's own Linux export library, as the installed package ships it."""
    return Path(pythonfmu.__file__).parent / "resources" / "binaries" / PLATFORM / NAME


@functools.lru_cache(maxsize=None)
def source_sha256() -> str:
    """sha256 of the registry binary (read once per process)."""
    src = registry_binary()
    try:
        return hashlib.sha256(src.read_bytes()).hexdigest()
    except OSError as exc:
        raise ExportBinaryError(f"{src}: cannot read pythonfmu's export library ({exc.strerror})") from exc


def library_key() -> str:
    """What the edited binary is made from (part of every FMU's digest)."""
    return f"{source_sha256()[:16]}-edit{EDIT_VERSION}"


def export_binary(cache_dir: str | Path | None = None) -> Path:
    """Path of the edited ``libpythonfmu-export.so`` (made on first use, then cached)."""
    from .cache import cache_root, temp_name

    target = (Path(cache_dir) if cache_dir else cache_root() / "export-binary") / library_key() / NAME
    if target.exists():
        return target
    src = registry_binary()
    edited, _ = drop_fini_function(src.read_bytes(), str(src))
    edited, _ = keep_instance_on_exception(edited, str(src))
    edited, _ = errors_not_fatal(edited, str(src))
    if not is_edited(edited, str(src)):  # re-read what was written: the function is no longer run
        raise ExportBinaryError(f"{src}: the edit did not take (onLibraryUnload still in DT_FINI_ARRAYSZ)")
    if not instance_kept(edited, str(src)) or not state_errors_edited(edited, str(src)):
        raise ExportBinaryError(f"{src}: the state edits did not take (references dropped or fmi2Fatal returned)")
    target.parent.mkdir(parents=True, exist_ok=True)
    staged = temp_name(target)
    staged.write_bytes(edited)
    os.replace(staged, target)  # atomic: concurrent builds agree
    return target


def main(argv=None) -> int:
    """``python -m fmus.export_binary [FILE...]``: edit files in place (default: print the
    cached edited library's path)."""
    import sys

    files = sys.argv[1:] if argv is None else argv
    if not files:
        print(export_binary())
        return 0
    for f in files:
        data = Path(f).read_bytes()
        edited, changed = drop_fini_function(data, f)
        if changed:
            Path(f).write_bytes(edited)
        print(f"{f}: {'onLibraryUnload dropped from the fini array' if changed else 'already edited'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
