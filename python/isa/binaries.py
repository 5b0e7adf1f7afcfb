"""What a shipped binary exports, imports and needs, read with LLVM's tools (independent of
the packager's own Mach-O code), and an ad-hoc code signature checked page by page."""

import hashlib
import re
import shutil
import struct
import subprocess


def tool(name):
    """An LLVM tool under its plain or its Debian versioned name (llvm-lipo-14)."""
    found = shutil.which(name) or next(
        (shutil.which(f"{name}-{v}") for v in range(30, 10, -1) if shutil.which(f"{name}-{v}")),
        None)
    if not found:
        raise FileNotFoundError(f"{name} is missing (Debian package llvm)")
    return found


def _run(*args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


def kind(path):
    head = path.read_bytes()[:4]
    if head == b"\x7fELF":
        return "elf"
    if head[:2] == b"MZ":
        return "pe"
    if head in (b"\xca\xfe\xba\xbe", b"\xcf\xfa\xed\xfe"):
        return "macho"
    raise ValueError(f"{path}: unknown binary format")


def macho_arch(triple):
    return {"x86_64": "x86_64", "aarch64": "arm64"}[triple.split("-")[0]]


def elf_exports(path):
    out = _run(tool("llvm-nm"), "-D", "--defined-only", "--format=just-symbols", str(path))
    return sorted(out.split())


def pe_exports(path):
    out = _run(tool("llvm-readobj"), "--coff-exports", str(path))
    return sorted(re.findall(r"^\s*Name: (\S+)$", out, re.M))


def pe_imports(path):
    out = _run(tool("llvm-readobj"), "--coff-imports", str(path))
    return sorted({m.lower() for m in re.findall(r"^\s*Name: (\S+\.dll)$", out, re.M | re.I)})


def macho_archs(path):
    return sorted(_run(tool("llvm-lipo"), "-archs", str(path)).split())


def macho_exports(path, arch):
    out = _run(tool("llvm-objdump"), "--macho", "--exports-trie", f"--arch={arch}", str(path))
    names = re.findall(r"^0x[0-9A-Fa-f]+\s+(\S+)", out, re.M)
    # Mach-O prefixes C names with an underscore.
    return sorted(n[1:] if n.startswith("_") else n for n in names)


def macho_minimum_os(path, arch):
    """The minimum macOS a slice declares (LC_BUILD_VERSION minos or LC_VERSION_MIN_MACOSX)."""
    out = _run(tool("llvm-objdump"), "--macho", "--private-headers", f"--arch={arch}", str(path))
    build = re.search(r"cmd LC_BUILD_VERSION.*?\n\s*minos (\S+)", out, re.S)
    if build:
        return build.group(1)
    legacy = re.search(r"cmd LC_VERSION_MIN_MACOSX.*?\n\s*version (\S+)", out, re.S)
    return legacy.group(1) if legacy else None


def elf_glibc_versions(path):
    """Every GLIBC_x.y version the binary's dynamic symbols need."""
    out = _run(tool("llvm-objdump"), "-T", str(path))
    return sorted({tuple(map(int, v)) for v in re.findall(r"GLIBC_(\d+)\.(\d+)", out)})


# Mach-O: fat header and slices (big-endian), thin header and load commands (little-endian).
FAT_MAGIC, MH_MAGIC_64 = 0xCAFEBABE, 0xFEEDFACF
CPU_TYPE_ARM64 = 0x0100000C
LC_CODE_SIGNATURE = 0x1D
CSMAGIC_EMBEDDED_SIGNATURE, CSMAGIC_CODEDIRECTORY = 0xFADE0CC0, 0xFADE0C02
CS_ADHOC = 0x2


def macho_slices(data):
    """(cputype, bytes) of each slice of a fat or thin Mach-O file."""
    if struct.unpack(">I", data[:4])[0] == FAT_MAGIC:
        count = struct.unpack(">I", data[4:8])[0]
        slices = []
        for i in range(count):
            cputype, _, offset, size, _ = struct.unpack(">iiIII", data[8 + 20 * i:28 + 20 * i])
            slices.append((cputype & 0xFFFFFFFF, data[offset:offset + size]))
        return slices
    return [(struct.unpack("<I", data[4:8])[0], data)]


def check_adhoc_signature(thin):
    """Checks an ad-hoc signature: every code page's SHA-256 equals the CodeDirectory's slot.

    Returns a description of what was checked; raises AssertionError on any mismatch."""
    magic, _, _, _, ncmds = struct.unpack("<IiiII", thin[:20])
    assert magic == MH_MAGIC_64, "not a 64-bit Mach-O slice"
    at, signature = 32, None
    for _ in range(ncmds):
        cmd, size = struct.unpack("<II", thin[at:at + 8])
        if cmd == LC_CODE_SIGNATURE:
            signature = struct.unpack("<II", thin[at + 8:at + 16])
        at += size
    assert signature, "no LC_CODE_SIGNATURE"
    start, length = signature
    assert start + length <= len(thin), "signature lies outside the slice"
    blob_magic, _, count = struct.unpack(">III", thin[start:start + 12])
    assert blob_magic == CSMAGIC_EMBEDDED_SIGNATURE, "no embedded signature SuperBlob"
    checked = []
    for i in range(count):
        _, offset = struct.unpack(">II", thin[start + 12 + 8 * i:start + 20 + 8 * i])
        cd = start + offset
        (cd_magic, _, _, flags, hash_offset, ident_offset, _, code_slots, code_limit, hash_size,
         hash_type, _, page_shift) = struct.unpack(">IIIIIIIIIBBBB", thin[cd:cd + 40])
        if cd_magic != CSMAGIC_CODEDIRECTORY:
            continue
        assert flags & CS_ADHOC, "CodeDirectory is not ad-hoc"
        assert hash_type == 2 and hash_size == 32, "CodeDirectory hash is not SHA-256"
        assert code_limit == start, "signature does not cover the slice up to itself"
        page = 1 << page_shift
        assert code_slots == -(-code_limit // page), "slot count does not match the code size"
        for slot in range(code_slots):
            want = thin[cd + hash_offset + 32 * slot:cd + hash_offset + 32 * (slot + 1)]
            got = hashlib.sha256(thin[slot * page:min((slot + 1) * page, code_limit)]).digest()
            assert got == want, f"page {slot} does not match its hash"
        identifier = thin[cd + ident_offset:thin.index(b"\0", cd + ident_offset)].decode()
        checked.append(f"{code_slots} pages, identifier {identifier}")
    assert checked, "no CodeDirectory in the signature"
    return checked


def arm64_slice(data):
    return next(body for cputype, body in macho_slices(data) if cputype == CPU_TYPE_ARM64)
