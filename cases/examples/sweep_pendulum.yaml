# A sweep over the spring pendulum (spring_pendulum.yaml): spring stiffness and bob mass on a
# 3 x 3 grid; per variant the largest spring force, the time of the deepest swing and where the
# bob ends up.  mjm sweep cases/examples/sweep_pendulum.yaml -o out/sweep
mjm_sweep: 1
base: spring_pendulum.yaml        # relative to this file
sampling: {method: grid}          # or {method: latin_hypercube, samples: 20, seed: 1}
parameters:
  - {name: stiffness, path: tissues.spring.stiffness, unit: N/mm, values: [0.1, 0.2, 0.4]}
  - {name: mass, path: bodies.bob.mass, unit: kg, values: [0.5, 1, 2]}
outputs:
  - {name: peak_force, channel: spring.force, stat: max}
  - {name: t_lowest, channel: bob.z, stat: t_min}
  - {name: final_z, channel: bob.z, stat: final}
