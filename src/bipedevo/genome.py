"""The fixed-length binary chromosome (paper Sec. II-C): named bit fields, decode and encode.

Each field holds `size` values of `bits` bits each, mapped linearly onto
[low, high]. Gray code is the default: neighbouring values differ in one bit,
so a single bit-flip mutation makes a small step as often as a large one
(plain binary has "Hamming cliffs", e.g. 0111 -> 1000); docs/paper.md says why.
Decoding is vectorised over a batch of chromosomes, batch-first.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np


class GenomeError(ValueError):
    """Bits of the wrong shape or values outside a field's range."""


@dataclass(frozen=True)
class GenomeField:
    name: str
    bits: int
    low: float
    high: float
    shape: tuple[int, ...] = ()
    doc: str = ""

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def total_bits(self) -> int:
        return self.bits * self.size


class GenomeLayout:
    """An ordered list of fields; the chromosome is their bits, end to end."""

    def __init__(self, fields: Iterable[GenomeField], encoding: Literal["gray", "binary"] = "gray"):
        self.fields = tuple(fields)
        self.encoding = encoding
        names = [f.name for f in self.fields]
        if len(set(names)) != len(names):
            raise GenomeError(f"duplicate field names in {names}")
        for f in self.fields:
            if f.bits < 1 or f.bits > 52:
                raise GenomeError(f"field {f.name}: bits must be in [1, 52], got {f.bits}")
            if not f.low < f.high:
                raise GenomeError(f"field {f.name}: low {f.low} must be below high {f.high}")
        offsets = np.cumsum([0] + [f.total_bits for f in self.fields])
        self.slices = {
            f.name: slice(int(a), int(b)) for f, a, b in zip(self.fields, offsets, offsets[1:], strict=False)
        }
        self.total_bits = int(offsets[-1])

    def __getitem__(self, name: str) -> GenomeField:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(name)

    def _check(self, bits: np.ndarray) -> np.ndarray:
        bits = np.asarray(bits)
        if bits.ndim != 2 or bits.shape[1] != self.total_bits:
            raise GenomeError(
                f"chromosomes must be an (n, {self.total_bits}) array of bits, got shape {bits.shape}"
            )
        if bits.dtype != bool and not np.isin(bits, (0, 1)).all():
            raise GenomeError("chromosomes must hold only 0 and 1")
        return bits.astype(np.uint8, copy=False)

    def decode(self, bits: np.ndarray) -> dict[str, np.ndarray]:
        """Each field's values, (n, *shape), from (n, total_bits) chromosomes."""
        bits = self._check(bits)
        n = bits.shape[0]
        out: dict[str, np.ndarray] = {}
        for f in self.fields:
            chunk = bits[:, self.slices[f.name]].reshape(n, f.size, f.bits)
            if self.encoding == "gray":
                chunk = np.bitwise_xor.accumulate(chunk, axis=2)
            weights = 2.0 ** np.arange(f.bits - 1, -1, -1)
            integer = chunk @ weights  # exact: integers below 2**53
            values = f.low + (f.high - f.low) * (integer / (2**f.bits - 1))
            out[f.name] = values.reshape(n, *f.shape)
        return out

    def encode(self, values: Mapping[str, Any]) -> np.ndarray:
        """The chromosomes whose decoded values are nearest to values (every field needed)."""
        missing = [f.name for f in self.fields if f.name not in values]
        if missing:
            raise GenomeError(f"encode needs every field; missing {missing}")
        n = None
        parts = []
        for f in self.fields:
            v = np.asarray(values[f.name], float)
            v = v.reshape(v.shape[0], f.size) if v.ndim > 0 else v.reshape(1, 1)
            if n is None:
                n = v.shape[0]
            if v.shape[0] != n:
                raise GenomeError(f"field {f.name}: {v.shape[0]} rows, expected {n}")
            tol = 1e-9 * (f.high - f.low)
            if (v < f.low - tol).any() or (v > f.high + tol).any():
                raise GenomeError(f"field {f.name}: values outside [{f.low}, {f.high}]")
            integer = np.rint((v - f.low) / (f.high - f.low) * (2**f.bits - 1)).astype(np.int64)
            integer = np.clip(integer, 0, 2**f.bits - 1)
            if self.encoding == "gray":
                integer = integer ^ (integer >> 1)
            shifts = np.arange(f.bits - 1, -1, -1)
            parts.append(((integer[..., None] >> shifts) & 1).reshape(v.shape[0], -1))
        return np.concatenate(parts, axis=1).astype(np.uint8)

    @property
    def genes(self) -> int:
        """How many genes (a field's every element) a chromosome has."""
        return sum(f.size for f in self.fields)

    def from_unit(self, unit: np.ndarray) -> np.ndarray:
        """The chromosomes of genes given as real numbers in [0, 1], (n, genes) in the fields'
        order (0 a field's low end, 1 its high end), each at its nearest code: what an optimiser
        of real vectors (CMA-ES, an evolution strategy) asks with."""
        unit = np.atleast_2d(np.asarray(unit, float))
        if unit.ndim != 2 or unit.shape[1] != self.genes:
            raise GenomeError(f"genes must be an (n, {self.genes}) array in [0, 1], got shape {unit.shape}")
        if not np.isfinite(unit).all() or (unit < 0).any() or (unit > 1).any():
            raise GenomeError("genes must be finite and in [0, 1]")
        values, start = {}, 0
        for f in self.fields:
            u = unit[:, start : start + f.size]
            values[f.name] = f.low + (f.high - f.low) * u
            start += f.size
        return self.encode(values)

    def random(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n chromosomes of fair coin flips."""
        return rng.integers(0, 2, size=(n, self.total_bits), dtype=np.uint8)

    def describe(self) -> dict[str, Any]:
        """The layout as plain data: what `bipedevo info --json` prints."""
        return {
            "encoding": self.encoding,
            "total_bits": self.total_bits,
            "fields": [
                {
                    "name": f.name,
                    "bits": f.bits,
                    "count": f.size,
                    "shape": list(f.shape),
                    "total_bits": f.total_bits,
                    "low": f.low,
                    "high": f.high,
                    "start": self.slices[f.name].start,
                    "doc": f.doc,
                }
                for f in self.fields
            ],
        }


def to_hex(bits: np.ndarray) -> str:
    """One chromosome as hex (bits packed MSB first, padded with zeros to a whole byte)."""
    return np.packbits(np.asarray(bits, np.uint8)).tobytes().hex()


def from_hex(text: str, total_bits: int) -> np.ndarray:
    try:
        raw = bytes.fromhex(text)
    except ValueError as exc:
        raise GenomeError(f"not a hex chromosome: {text[:40]!r}") from exc
    bits = np.unpackbits(np.frombuffer(raw, np.uint8))
    if len(bits) < total_bits or bits[total_bits:].any():
        raise GenomeError(f"hex chromosome does not hold {total_bits} bits")
    return bits[:total_bits].copy()
