# rotor_rig damaged-bearing study: the paper's damage formulation (§3.5, Fig. 5), a velocity source on the inner-race contact.
# ../paper_20sim.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper_20sim.yaml

rotor:
  shaft:
    modal_damping: 0.1          # Table 1's modal damping coefficient, on the flexible modes
