# Ablation, not a thesis case: the support ankle's damping of the torso's pitch rate (thesis
# Table 5.1, eq. 5.15) switched off, the ZMP compensator kept. Without it the body rocks on the
# foot as the joint moves, and the knee and ankle sweeps fall part-way. Each fall is a row with
# Stable = False in the Intermediate workbook (README "What physics changes").
physics:
  ankle_damping_s: 0.0
