"""Evaluation: bits to robots to episodes to objectives. The decoding of a chromosome into
robots (phenotype), the perturbed episodes (scenarios), the run's plan of which episodes each
generation sees (plan), and the evaluators that simulate a generation: local threads, Ray, a
sweep's lockstep."""
