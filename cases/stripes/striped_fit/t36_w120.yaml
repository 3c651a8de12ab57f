# The continuum with the rheology of our DEM's striped state (docs/stripes_dem.md, "The rheology of
# the striped state"): `stripes fit` of the 36 deg run in the 8 x 120.15 box (k_n 6e5), over the
# blocks with mid-times in [230, 280] (the n = 1 stripe grown; the flow still accelerating), every
# y-z cell 2 d from the base and the surface (the plug and the boiling layer alike, as the PRL's
# Fig. 3f). Valid only over the fitted I-range, 0.455-1.335; its mu(I) peaks at 0.633 (I = 0.96,
# atan = 32.33 deg): no steady uniform flow exists above that angle. Depth: the run's flow height
# at t = 230-280 (24 d).
flow:
  model: C
  theta: 32.0       # deg
  depth: 24.0       # d
rheology:
  mu_law: poly
  mu_poly: -0.3862087914,2.84728549,-2.618073302,0.7892038128
  mu_range: 0.4551310508,1.335080276
  phi_law: quadratic
  phi_quad: 0.5685080043,-0.1125907719,-0.04195648679
  phi_range: 0.4551310508,1.335080276
base:
  branch: rising
