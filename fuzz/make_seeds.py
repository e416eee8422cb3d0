"""Writes the fuzz targets' seed corpora (fuzz/corpus/<target>/), deterministically: valid inputs of every form and
a few refusals, in each target's input format (fuzz/fuzz_*.cpp). Run it again after changing a format:

    .venv/bin/python fuzz/make_seeds.py
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def packet(seq: int, t: float, values, pose: bool = False) -> bytes:
    """The binary cue packet, written out independently of the C++ encoder (docs/live.md)."""
    body = struct.pack("<IHHId6d", 0x4C534D31, 1, 1 if pose else 0, seq, t, *values)
    return body + struct.pack("<I", zlib.crc32(body))


def datagrams(items: list[bytes], gap: int = 100) -> bytes:
    """fuzz_cue's input: each datagram as a length byte and its bytes, then the gap byte (× 0.1 ms)."""
    return b"".join(bytes([len(d)]) + d + bytes([gap]) for d in items)


def cue_seeds() -> dict[str, bytes]:
    text = [f"{k},{k / 100:.2f},0.01,-0.02,0.003,0.1,-0.2,9.81".encode() for k in range(20)]
    poses = [f"{k},{k / 100:.2f},0.01,-0.02".encode() for k in range(20)]
    binary = [packet(k, k / 100, [0.01 * k, -0.02, 0.0, 0.1, -0.2, 9.81]) for k in range(20)]
    bin_poses = [packet(k, k / 100, [0.001 * k, 0.002, 0, 0, 0, 0], pose=True) for k in range(20)]
    commands = [b"ENGAGE", b"PAUSE", b"INTENSITY 0.5", b"RESUME", b"PARK", b"RESET\n"]
    restart = [*text[:10], b"0,0.00,0,0,0,0,0,9.81", *text[1:5]]
    bad = [b"1,0x1p-3,0,0", b"1,nan,0,0", packet(3, 0.0, [0] * 6)[:-1], b"\x00" * 72, text[3], text[2]]
    return {
        "text_cues": datagrams(text),
        "poses": datagrams(poses),
        "binary_cues": datagrams(binary),
        "binary_poses": datagrams(bin_poses),
        "commands": datagrams(commands + text[:5]),
        "restart": datagrams(restart),
        "refusals": datagrams(text[:3] + bad),
        "fast": datagrams(binary, gap=5),
    }


def reference_seeds() -> dict[str, bytes]:
    lengths = "t,s1,s4\n" + "".join(f"{k / 100:.2f},0.5,{0.5 + 1e-4 * k:.4f}\n" for k in range(50))
    poses = "# a comment\nt,roll,pitch\n" + "".join(f"{k / 100:.2f},{0.001 * k:.3f},-0.01\n" for k in range(50))
    return {
        "lengths": b"\x00" + lengths.encode(),
        "lengths_overtravel": b"\x01" + lengths.encode(),
        "poses": b"\x00" + poses.encode(),
        "cut_off": b"\x00" + lengths.encode()[:-3],
        "bad_number": b"\x00t,s1,s4\n0,0.5,0.5\n0.01,0x1p-1,0.5\n",
    }


def config_seeds() -> dict[str, bytes]:
    default = (ROOT / "configs" / "default.toml").read_bytes()
    gains = b"[controller]\nrate_hz = 2000.0\n[controller.actuator1]\nkp = 1.2e6\n"
    return {
        "default": b"\x00" + default,
        "gains": b"\x01" + gains,
        "small": b"\x00[live]\ncue_timeout_s = 0.2\n[plan]\nf_gr_hz = 4.0\n",
        "bad": b"\x00[controller]\nrate_hz = 300.0\n",
    }


def main() -> None:
    for target, seeds in (("cue", cue_seeds()), ("reference", reference_seeds()), ("config", config_seeds())):
        folder = HERE / "corpus" / target
        folder.mkdir(parents=True, exist_ok=True)
        for name, data in seeds.items():
            (folder / name).write_bytes(data)
        print(f"{folder}: {len(seeds)} seeds")


if __name__ == "__main__":
    main()
