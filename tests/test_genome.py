from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bipedevo.genome import GenomeError, GenomeField, GenomeLayout, from_hex, to_hex

LAYOUT = GenomeLayout(
    [
        GenomeField("a", 8, 0.0, 1.0),
        GenomeField("w", 5, -2.0, 2.0, (2, 3)),
        GenomeField("b", 3, 10.0, 17.0, (4,)),
    ]
)


def test_layout_counts_bits_and_offsets() -> None:
    assert LAYOUT.total_bits == 8 + 5 * 6 + 3 * 4
    assert LAYOUT.slices["w"] == slice(8, 38)
    d = LAYOUT.describe()
    assert [f["name"] for f in d["fields"]] == ["a", "w", "b"] and d["total_bits"] == 50


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_encode_decode_round_trip(seed: int) -> None:
    rng = np.random.default_rng(seed)
    bits = LAYOUT.random(5, rng)
    values = LAYOUT.decode(bits)
    np.testing.assert_array_equal(LAYOUT.encode(values), bits)
    assert values["w"].shape == (5, 2, 3) and values["b"].shape == (5, 4)


def test_extremes_map_to_low_and_high() -> None:
    zeros = np.zeros((1, LAYOUT.total_bits), np.uint8)
    assert LAYOUT.decode(zeros)["a"][0] == 0.0
    top = LAYOUT.encode({"a": [1.0], "w": np.full((1, 2, 3), 2.0), "b": np.full((1, 4), 17.0)})
    v = LAYOUT.decode(top)
    assert v["a"][0] == 1.0 and (v["w"] == 2.0).all() and (v["b"] == 17.0).all()
    np.testing.assert_allclose(
        LAYOUT.decode(LAYOUT.encode({"a": [0.5], "w": np.zeros((1, 2, 3)), "b": np.full((1, 4), 13.0)}))["b"],
        13.0,
    )


def test_gray_code_neighbours_differ_in_one_bit() -> None:
    layout = GenomeLayout([GenomeField("x", 6, 0.0, 63.0)], "gray")
    codes = layout.encode({"x": np.arange(64.0)})
    assert (np.abs(np.diff(codes.astype(int), axis=0)).sum(axis=1) == 1).all()
    plain = GenomeLayout([GenomeField("x", 6, 0.0, 63.0)], "binary").encode({"x": np.arange(64.0)})
    assert (np.abs(np.diff(plain.astype(int), axis=0)).sum(axis=1) > 1).any()  # Hamming cliffs


def test_bad_chromosomes_are_clear_errors() -> None:
    with pytest.raises(GenomeError, match=r"\(n, 50\)"):
        LAYOUT.decode(np.zeros((2, 49), np.uint8))
    with pytest.raises(GenomeError, match="only 0 and 1"):
        LAYOUT.decode(np.full((1, 50), 2))
    with pytest.raises(GenomeError, match="outside"):
        LAYOUT.encode({"a": [2.0], "w": np.zeros((1, 2, 3)), "b": np.full((1, 4), 12.0)})


def test_hex_round_trip() -> None:
    bits = LAYOUT.random(1, np.random.default_rng(3))[0]
    assert (from_hex(to_hex(bits), LAYOUT.total_bits) == bits).all()
    with pytest.raises(GenomeError):
        from_hex("zz", 8)
