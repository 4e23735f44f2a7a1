"""The engine: steppers over the model's kernels, sensor streams, the reference solver."""

# the compiled kernels whose cost the benchmarks report (benchmarks/realtime.py), as module:function
KERNELS = ("rotor_rig.model.assembly:assembly_rhs", "rotor_rig.engine.rosenbrock_w2:rosenbrock_w2_steps",
           "rotor_rig.engine.linearly_implicit_euler:linearly_implicit_euler_steps")
