# rotor_rig damaged-bearing study: contact damping only in contact (c δ̇ H(δ)) instead of regardless of clearance.
# ../paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper.yaml

contact:
  damping_model: in_contact      # study: c δ̇ H(δ)
simulation:
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ (balls, cages, rings)
