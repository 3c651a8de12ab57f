# The continuum with the rheology of our DEM's striped state (docs/stripes_dem.md, "The rheology of
# the striped state"): `stripes fit` of the 34 deg run in the 8 x 60.075 box (k_n 5e5), over the
# blocks with mid-times in [250, 300] (the n = 1 stripe grown; the flow still accelerating), every
# y-z cell 2 d from the base and the surface (the plug and the boiling layer alike, as the PRL's
# Fig. 3f). Valid only over the fitted I-range, 0.471-1.102; its mu(I) rises to 0.651 at the end of that range (I = 1.10,
# atan = 33.06 deg): no steady uniform flow within the range above that angle. Depth: the run's flow height
# at t = 250-300 (22.4 d).
flow:
  model: C
  theta: 32.0       # deg
  depth: 22.4       # d
rheology:
  mu_law: poly
  mu_poly: -0.07344725116,2.307248403,-2.521081353,0.9291478196
  mu_range: 0.4709735607,1.102006729
  phi_law: quadratic
  phi_quad: 0.5770912642,-0.1146101107,-0.04774578236
  phi_range: 0.4709735607,1.102006729
base:
  branch: rising
