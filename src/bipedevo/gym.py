"""The Gymnasium environment of an evolved robot (interop/gym_env.py); importing this registers
`bipedevo/Biped-v0`. Needs the optional extra: pip install "bipedevo[gym]"."""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError('bipedevo.gym needs Gymnasium: pip install "bipedevo[gym]"') from exc

from bipedevo.interop.gym_env import ENV_ID, BipedEnv, register_envs

register_envs()

__all__ = ["ENV_ID", "BipedEnv", "register_envs"]
