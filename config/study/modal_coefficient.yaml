# rotor_rig damaged-bearing study: Table 1's modal damping 0.1 read as a coefficient (1/s) on the mass-normalised modal velocities.
# ../paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper.yaml

rotor:
  shaft:
    modal_damping_reading: mass_normalised_coefficient  # study: c = 0.1 1/s, ζ_n = c/(2ω_n)
simulation:
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ (balls, cages, rings)
