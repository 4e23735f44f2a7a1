# rotor_rig scenario: the paper's damaged-bearing run-up, closest to its Figs 9–11 (docs/reproduction.md, the damaged-bearing study): the paper's velocity-source damage (§3.5) and the shaft damping that gives its ≈ 5 s free vibration — ζ_s = 0.013, FITTED to that result (ζ = 0.0022 on the first system mode; Table 1's 0.1 gives 0.55 s).
# paper.yaml (its `base:`, Table 1) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: paper.yaml

rotor:
  shaft:
    modal_damping: 0.013          # study: FITTED to the paper's ≈ 5 s free vibration (ζ = 0.0022 on the first system mode; Table 1 says 0.1)
damage:
  formulation: velocity_source  # study: the paper's modulated flow source on δ̇ (§3.5)
simulation:
  jacobian_every: 4              # steps between refactorisations of W = I − γhJ (balls, cages, rings)
