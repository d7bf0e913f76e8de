"""Assessing an evolved robot after the fact: its gait in numbers (gait_metrics) and its episode
under a suite of perturbations (robustness). Both re-simulate the robot; neither is part of the
evolution, which stays the paper's."""
