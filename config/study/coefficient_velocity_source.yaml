# rotor_rig damaged-bearing study: Table 1's modal damping read as a coefficient on mass-normalised modal velocities, with the paper's velocity-source damage (§3.5).
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

rotor:
  shaft:
    modal_damping: 0.1          # Table 1's modal damping coefficient, on the flexible modes
    modal_damping_reading: mass_normalised_coefficient  # study: c = 0.1 1/s, ζ_n = c/(2ω_n)
