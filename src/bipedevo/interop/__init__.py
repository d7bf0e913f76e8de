"""Taking an evolved robot elsewhere: MJCF export and replay, video, the MuJoCo viewer, Gymnasium.

- export.py: robot.xml + controller.json, and the replay from those two files alone;
- schema.py: the check of a controller.json before replay;
- robot.py: an evolved robot loaded from a run or an export, ready to step;
- render.py: an MP4 of the episode with MuJoCo's renderer;
- viewer.py: the episode live in MuJoCo's interactive viewer;
- gym_env.py: a Gymnasium environment of an evolved body (optional extra `gym`).
"""
