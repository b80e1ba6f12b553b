"""Property tests of the Peltier protocol codec against a pure-Python reference.

The reference below is written from the specification (docs/protocol.md): CRC-16/CCITT-FALSE
bit by bit, COBS per Cheshire & Baker (1999), frames as COBS(version | type | seq | payload |
CRC LSB first) + 0x00, and a streaming decoder that splits at 0x00 and accepts a fragment only
when it is a canonical COBS encoding of 5..64 bytes with a matching CRC. Random data come from
numpy's generator; every check compares the C++ codec with the reference.
"""
import binascii

import numpy as np
import pytest

from fracpp import _core

MAX_FRAME = 64
MAX_PAYLOAD = MAX_FRAME - 5


def ref_crc(data: bytes) -> int:
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def ref_cobs_encode(data: bytes) -> bytes:
    out = bytearray()
    run = bytearray()
    for i, byte in enumerate(data):
        if byte == 0:
            out.append(len(run) + 1)
            out += run
            run.clear()
        else:
            run.append(byte)
            if len(run) == 254 and i + 1 < len(data):
                out.append(0xFF)
                out += run
                run.clear()
    out.append(len(run) + 1)
    out += run
    return bytes(out)


def ref_cobs_decode(data: bytes):
    """Decoded bytes, or None when data is not a canonical encoding."""
    if not data:
        return None
    out = bytearray()
    i = 0
    while i < len(data):
        code = data[i]
        if code == 0 or i + code > len(data):
            return None
        block = data[i + 1 : i + code]
        if 0 in block:
            return None
        out += block
        i += code
        if code != 0xFF and i < len(data):
            out.append(0)
    # Canonical means: re-encoding gives the same bytes.
    return bytes(out) if ref_cobs_encode(bytes(out)) == data else None


def ref_frame(version: int, type_: int, seq: int, payload: bytes) -> bytes:
    body = bytes([version, type_, seq]) + payload
    return ref_cobs_encode(body + ref_crc(body).to_bytes(2, "little")) + b"\x00"


def ref_decode_stream(stream: bytes):
    frames = []
    for fragment in stream.split(b"\x00")[:-1]:
        if not fragment:
            continue
        raw = ref_cobs_decode(fragment)
        if raw is None or not 5 <= len(raw) <= MAX_FRAME:
            continue
        if ref_crc(raw[:-2]) != int.from_bytes(raw[-2:], "little"):
            continue
        frames.append((raw[0], raw[1], raw[2], raw[3:-2]))
    return frames


def random_bytes(rng, n, zero_probability):
    data = rng.integers(1, 256, size=n, dtype=np.uint8)
    data[rng.random(n) < zero_probability] = 0
    return data.tobytes()


def test_crc_check_values_and_stdlib_agree():
    assert _core.crc16_ccitt_false(b"123456789") == 0x29B1  # the CRC catalogue's check value
    assert ref_crc(b"123456789") == 0x29B1
    rng = np.random.default_rng(1)
    for _ in range(300):
        data = random_bytes(rng, int(rng.integers(0, 200)), 0.1)
        expected = ref_crc(data)
        assert binascii.crc_hqx(data, 0xFFFF) == expected
        assert _core.crc16_ccitt_false(data) == expected


def test_cobs_matches_reference_on_random_data():
    rng = np.random.default_rng(2)
    for _ in range(400):
        n = int(rng.integers(0, 800))
        data = random_bytes(rng, n, float(rng.choice([0.0, 0.001, 0.05, 0.5])))
        encoded = _core.cobs_encode(data)
        assert encoded == ref_cobs_encode(data)
        assert 0 not in encoded
        assert _core.cobs_decode(encoded) == data


def test_cobs_decode_agrees_with_reference_on_arbitrary_input():
    rng = np.random.default_rng(3)
    for _ in range(3000):
        data = random_bytes(rng, int(rng.integers(1, 40)), 0.02)
        expected = ref_cobs_decode(data)
        if expected is None:
            with pytest.raises(ValueError):
                _core.cobs_decode(data)
        else:
            assert _core.cobs_decode(data) == expected


def test_frames_match_reference_and_decode_back_to_back():
    rng = np.random.default_rng(4)
    stream = bytearray(b"\x00")
    expected = []
    for _ in range(500):
        version, type_, seq = (int(v) for v in rng.integers(0, 256, size=3))
        payload = random_bytes(rng, int(rng.integers(0, MAX_PAYLOAD + 1)), 0.2)
        frame = _core.encode_frame(type_, seq, payload, version=version)
        assert frame == ref_frame(version, type_, seq, payload)
        stream += frame
        expected.append((version, type_, seq, payload))
    decoder = _core.PeltierFrameDecoder()
    assert decoder.push(bytes(stream)) == expected
    assert decoder.errors == 0


def test_decoder_agrees_with_reference_on_corrupted_streams():
    """Random frames with random substitutions, bit flips, drops and insertions: the decoder
    accepts exactly what the reference accepts, and never the original frame from a mutant."""
    rng = np.random.default_rng(5)
    accepted_mutants = 0
    for _ in range(4000):
        payload = random_bytes(rng, int(rng.integers(0, MAX_PAYLOAD + 1)), 0.1)
        original = _core.encode_frame(int(rng.integers(0, 256)), int(rng.integers(0, 256)), payload)
        body = bytearray(original[:-1])
        kind = rng.integers(0, 4)
        at = int(rng.integers(0, len(body)))
        if kind == 0:
            body[at] = (body[at] + int(rng.integers(1, 256))) % 256
        elif kind == 1:
            body[at] ^= 1 << int(rng.integers(0, 8))
        elif kind == 2:
            del body[at]
        else:
            body.insert(at, int(rng.integers(1, 256)))
        stream = b"\x00" + bytes(body) + b"\x00"
        decoder = _core.PeltierFrameDecoder()
        got = decoder.push(stream)
        assert got == ref_decode_stream(stream)
        assert all(ref_frame(*f) != original for f in got)
        accepted_mutants += len(got)
    # CRC-16 lets through about 2^-16 of the structural corruptions: expect none in 4000.
    assert accepted_mutants <= 2


def test_decoder_agrees_with_reference_on_random_garbage():
    rng = np.random.default_rng(6)
    for zero_probability in (0.01, 0.05, 0.2):
        stream = random_bytes(rng, 50000, zero_probability) + b"\x00"
        decoder = _core.PeltierFrameDecoder()
        assert decoder.push(stream) == ref_decode_stream(stream)


def test_decoder_reports_the_reason_and_resynchronises():
    decoder = _core.PeltierFrameDecoder()
    good = _core.encode_frame(6, 9, b"\x01\x02")
    assert decoder.push(b"\x33" * 300 + b"\x00") == []
    assert decoder.last_error == "overflow"
    bad = bytearray(good)
    bad[-2] ^= 0x01
    assert decoder.push(bytes(bad)) == []
    assert decoder.last_error in ("crc", "cobs")
    assert decoder.push(good) == [(1, 6, 9, b"\x01\x02")]
    assert decoder.errors == 2
    decoder.reset()
    assert decoder.errors == 0 and decoder.last_error == "none"


def test_bad_arguments_raise_value_errors_naming_them():
    with pytest.raises(ValueError, match="type"):
        _core.encode_frame(256, 0)
    with pytest.raises(ValueError, match="seq"):
        _core.encode_frame(1, -1)
    with pytest.raises(ValueError, match="payload"):
        _core.encode_frame(1, 0, bytes(MAX_PAYLOAD + 1))
    with pytest.raises(ValueError, match="COBS"):
        _core.cobs_decode(b"\x05\x01")
    assert _core.cobs_decode(b"\x01") == b""
    assert _core.PELTIER_PROTOCOL_VERSION == 1
    assert _core.PELTIER_MAX_PAYLOAD == MAX_PAYLOAD
