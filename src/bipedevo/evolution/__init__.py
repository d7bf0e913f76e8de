"""Evolution: the chromosome, its decoding into robots, the genetic operators, the objectives,
the evaluators that simulate a generation (local, Ray, a sweep's lockstep) and the two-phase GA."""
