# Regression rows that are not stable: the dense glass beads of issue 17 (Jop 2006 friction,
# Phi = 0.65 - 0.3 I, mu_b = 0, h = 20) at 29.85 deg, just above the stripe onset: the stationary
# surface mode grows at k ~ 0.5-4 (independent solver: +6.3042e-3 at k = 0.9).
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
