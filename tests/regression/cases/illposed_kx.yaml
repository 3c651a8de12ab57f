# Regression rows that are ill-posed: model I (Jop 2006 glass beads, h = 20) at 21.5 deg, where
# I_theta ~ 0.0135 lies below Barker et al.'s (2015) window; at k_x = 1 the rightmost eigenvalue grows
# without bound with the degree (docs/numerics.md: 15.8, 51.7 at degrees 32, 49).
flow:
  model: I
  theta: 21.5
  depth: 20.0
rheology:
  mu_law: jop
  mu_s: 0.3818628674187188
  mu_2: 0.6434683848584607
  I_0: 0.279
  phi_law: linear
  phi_max: 0.6
  phi_slope: 0.2
column:
  degree: 32
  map: sqrt
dispersion:
  kx: 1.0
  k_min: 0.01
  k_max: 1.0
  k_num: 6
  k_spacing: log
