# Twice as wide, short-period chute for the stripe sweep (issue 11): the PRL's contact law (dem_prl.yaml),
# box 8 (downslope) x 120.15 (cross-slope, the PRL's 120.15: room for n = 1 and 2 of the 60-wide box's mode), 10 d of solid.
# n = 10 lx ly / (pi/6) = 18358. theta and kn are set per run on the command line.
dem:
  lx: 8.0
  ly: 120.15
  theta: 37.0
  kn: 5.0e4
  e: 0.8
  mu: 0.5
  kt_ratio: 0.2857142857142857
  gamma_t: 0.0
  dt_fraction: 0.1
  skin: 0.15
  seed: 1
  base_layer: 4.0
  base_settle: 20.0
  base_keep: 1.5
  n: 18358
  t_end: 200.0
  series_dt: 0.5
  checkpoint_dt: 10.0
  progress: 30
