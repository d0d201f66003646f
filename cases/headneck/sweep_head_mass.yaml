# Monte Carlo over the head in the NBDL 15 g validation (nbdl_15g.yaml): Latin hypercube over
# the adult range of the head's mass in Beier et al. (1980), 3.66-5.76 kg, and the head CG
# 20-32 mm ahead of the condyles (the case assumes 26 mm); per variant the peak head CG
# acceleration along x, the lowest head CG, the peak C7-T1 shear and the peak C4-C5 moment.
#   mjm sweep cases/headneck/sweep_head_mass.yaml -o out/sweep_head_mass
mjm_sweep: 1
base: nbdl_15g.yaml
sampling: {method: latin_hypercube, samples: 8, seed: 1}
parameters:
  - {name: head_mass, path: bodies.head.mass, unit: kg, min: 3.66, max: 5.76}
  - {name: head_cg_x, path: bodies.head.position.0, unit: mm, min: 20, max: 32}
outputs:
  - {name: peak_head_ax, channel: head.ax, stat: min}       # [m/s^2], the sled decelerates in -x
  - {name: lowest_head_z, channel: head.z, stat: min}       # [m]
  - {name: peak_c7t1_shear, channel: C7T1.fx, stat: absmax} # [N]
  - {name: peak_c4c5_moment, channel: C4C5.my, stat: min}   # [N m], flexion negative
