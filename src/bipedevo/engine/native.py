"""MuJoCo's C library as compiled code sees it: mj_step by address, and typed views of raw pointers.

The compiled loop (loop.py) calls mj_step itself, from Numba code without the
GIL, on one MjData per robot. Nothing here reads a C struct by a hard-coded
offset: every address comes from the bindings' own views (MjModel._address,
MjData._address, the data pointer of each NumPy view such as data.qpos), which
are stable for the lifetime of an MjData because its arrays are allocated once.
verify() checks at import that compiled stepping reproduces mujoco.mj_step bit
for bit on a probe model; if anything differs (another MuJoCo build, a library
that is not the one the bindings use), the compiled loop is declared
unavailable and the NumPy loop runs instead.
"""

from __future__ import annotations

import ctypes
import glob
import hashlib
import os
from pathlib import Path
from typing import Any

import mujoco
import numba
import numpy as np
from llvmlite import binding as llvm
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


def _cache_dir() -> str:
    """Where Numba caches the compiled loop: a folder named by a digest of every engine source
    file and the library versions. Numba invalidates a cached function when its own file
    changes, not when a function it calls does (the loop inlines the kernels); a folder per
    digest makes any change to the engine, or a new Numba or MuJoCo, compile afresh."""
    digest = hashlib.sha256(f"{numba.__version__} {mujoco.__version__}".encode())
    # the loop inlines the free base's attitude and model C's controllers' routines and constants
    package = Path(__file__).parent.parent
    outside = [
        package / "simulation" / "frames.py",
        *(package / "controllers" / f for f in ("pattern.py", "oscillator3d.py")),
    ]
    for source in [*sorted(Path(__file__).parent.glob("*.py")), *outside]:
        digest.update(source.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "bipedevo"
    )
    return os.path.join(base, "engine-" + digest.hexdigest()[:16])


# before any compiled function of the engine is defined (kernels.py and loop.py import this
# module first): Numba reads the folder when a function is decorated
numba.config.CACHE_DIR = _cache_dir()


def _library_path() -> str:
    """The libmujoco the bindings load: it sits beside them in the mujoco package."""
    candidates = sorted(glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco.so*")))
    if not candidates:
        raise OSError(f"no libmujoco.so beside the mujoco bindings in {os.path.dirname(mujoco.__file__)}")
    return candidates[0]


_lib = ctypes.CDLL(_library_path())
# compiled code calls MuJoCo by symbol name, which LLVM resolves to the library's addresses:
# unlike ctypes pointers baked into the code, names let Numba cache the compiled loop on disk
for _name in ("mj_step", "mj_forward", "mj_resetData", "mj_setState"):
    llvm.add_symbol(_name, ctypes.cast(getattr(_lib, _name), ctypes.c_void_p).value)
STATE_INTEGRATION = int(mujoco.mjtState.mjSTATE_INTEGRATION)


def _model_data_call(name: str) -> Any:
    """An intrinsic calling MuJoCo's void name(const mjModel*, mjData*) on int64 addresses."""

    def typer(typingctx: Any, model: Any, data: Any) -> Any:
        sig = types.void(types.int64, types.int64)

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            byte_pointer = ir.IntType(8).as_pointer()
            fnty = ir.FunctionType(ir.VoidType(), [byte_pointer, byte_pointer])
            fn = cgutils.get_or_insert_function(builder.module, fnty, name)
            builder.call(fn, [builder.inttoptr(a, byte_pointer) for a in args])
            return context.get_dummy_value()

        return sig, codegen

    typer.__name__ = name
    return intrinsic(typer)


mj_step = _model_data_call("mj_step")
mj_forward = _model_data_call("mj_forward")
mj_resetData = _model_data_call("mj_resetData")  # noqa: N816 (MuJoCo's name)


@intrinsic
def mj_setState(  # noqa: N802 (MuJoCo's name)
    typingctx: Any, model: Any, data: Any, state: Any, spec: Any
) -> Any:
    """mj_setState(m, d, state, spec): m, d and state (mjtNum*) as int64 addresses."""
    sig = types.void(types.int64, types.int64, types.int64, types.int64)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        byte_pointer = ir.IntType(8).as_pointer()
        double_pointer = ir.DoubleType().as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [byte_pointer, byte_pointer, double_pointer, ir.IntType(32)])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "mj_setState")
        m, d, x, k = args
        call_args = [
            builder.inttoptr(m, byte_pointer),
            builder.inttoptr(d, byte_pointer),
            builder.inttoptr(x, double_pointer),
            builder.trunc(k, ir.IntType(32)),
        ]
        builder.call(fn, call_args)
        return context.get_dummy_value()

    return sig, codegen


def _pointer_cast(element: Any, name: str, doc: str) -> Any:
    """An intrinsic that reads an int64 address as a pointer to element."""

    def typer(typingctx: Any, address: Any) -> Any:
        sig = types.CPointer(element)(types.int64)

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return builder.inttoptr(args[0], context.get_value_type(types.CPointer(element)))

        return sig, codegen

    typer.__name__, typer.__doc__ = name, doc
    return intrinsic(typer)


float_pointer = _pointer_cast(types.float64, "float_pointer", "an address as float64* (a view of MjData)")
int_pointer = _pointer_cast(types.int32, "int_pointer", "an address as int32* (MjData's warning counters)")


def address(array: np.ndarray) -> int:
    """The address of a view's first element."""
    return int(array.ctypes.data)


def warning_counts(data: mujoco.MjData) -> np.ndarray:
    """The live (nwarning,) view of data->warning[i].number: int32, one struct apart."""
    return np.asarray(data.warning.number)
