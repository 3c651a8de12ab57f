# A case with the rheology fitted to our DEM's uniform chutes (cases/calibration/make.sh; docs/cg.md):
# the PRL's contact law, 8 x 8 box, ~10 d of flow at 22-25 deg, coarse-grained with a Gaussian of
# sigma 0.5 d, fitted by `stripes fit` (mu cubic, Phi quadratic, block bootstrap). Valid only over
# the fitted I-range (0.025-0.22): the steady chutes of this depth do not reach larger I.
# The rheology block below is cases/calibration/rheology.yaml (its comments list every fit).
# The calibration study (cases/calibration/study.sh, docs/cg.md) finds 12 x 12 boxes flowing at 23 deg
# with a 6-9 % lower I than this 8 x 8 box (two runs): this mu(I) is probably a few per cent high in I.
flow:
  model: C
  theta: 24.0       # deg, inside the fitted range
  depth: 10.6       # d (the DEM's flow height at 24 deg)
rheology:
  mu_law: poly
  mu_poly: 0.4033978042,0.0195896488,5.731595004,-19.37488209
  mu_range: 0.02479009689,0.2193390821
  phi_law: quadratic
  phi_quad: 0.5830803609,-0.1113224474,-0.03557259291
  phi_range: 0.02479009689,0.2193390821
base:
  branch: rising
column:
  degree: 32
  map: sqrt
dispersion:
  k_min: 0.01
  k_max: 3.0
  k_num: 20
  k_spacing: log
