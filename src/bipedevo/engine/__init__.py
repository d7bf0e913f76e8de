"""The compiled episode loop (`sim.loop = "compiled"`): the controller and the per-step
read-outs run in compiled code beside MuJoCo, a whole episode per call (docs/engine.md).

rollout() is the one entry point: it runs the compiled loop where the controller has
a kernel and the loop verified itself, and the NumPy loop (simulation/numpy_loop.py, the reference)
otherwise.
"""

from bipedevo.engine.dispatch import compiled_loop_problem, python_act, rollout, rollout_models

__all__ = ["compiled_loop_problem", "python_act", "rollout", "rollout_models"]
