# rotor_rig study variant: config/study/integrated_rated_pi64.yaml with eq. 26's friction, μ(s) times the unclipped normal force κδ^1.5 H(δ) + c δ̇ (docs/model.md §3.4, §3.11; docs/reproduction.md: the paper's source at the paper's scale).
# integrated_rated_pi64.yaml (its `base:`) with the keys below changed; every other key is the base's (README,
# Configuration). SI units (angles in degrees where the key ends in _deg).
base: integrated_rated_pi64.yaml

contact:
  friction_normal: paper        # study: eq. 26's tangential force, μ times the unclipped normal force (docs/model.md §3.4)
