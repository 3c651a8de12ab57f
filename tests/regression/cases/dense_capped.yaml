# Regression rows that are unresolved: the dense glass beads of dense_unstable.yaml with the ladder capped
# at degree 41: the surface mode at k = 4 is not resolved there, its sign not certain; the point says
# so instead of guessing (dense_unstable.yaml resolves it at degree 107). With model C's top closure
# of phi the capped ladder certifies k ~ 1.7 (it did not before).
flow:
  model: C
  theta: 29.85
  depth: 20.0
rheology:
  mu_law: jop
  mu_s: 0.3818628674187188
  mu_2: 0.6434683848584607
  I_0: 0.279
  mu_b: 0.0
  phi_law: linear
  phi_max: 0.65
  phi_slope: 0.3
column:
  degree: 32
  map: sqrt
dispersion:
  k_min: 0.05
  k_max: 4.0
  k_num: 6
  k_spacing: log
  max_degree: 41
