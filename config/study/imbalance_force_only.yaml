# rotor_rig damaged-bearing study: the imbalance as the paper's eq. 11 centrifugal force only.
# ../paper.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: ../paper.yaml

rotor:
  imbalance_model: paper        # study: the eq. 11 force only
simulation:
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ (balls, cages, rings)
