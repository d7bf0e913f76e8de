"""Evolution: the genetic algorithm. The operators, the two phases (distance, then the Pareto
search over efficiency and regularity) and the validated choice of the preferred robot."""
