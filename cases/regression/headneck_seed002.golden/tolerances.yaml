# Regression of the seed 002 demonstration's head motion (issue 7): the head's position,
# orientation and rotation rate; the rest of bodies.csv is not under regression.
# |fresh - golden| <= abs + rel * |golden|, values in the CSV's units (m, deg, rad/s).
only: ["head.x", "head.z", "head.ry", "head.qw", "head.qy", "head.wy"]
columns:
  - {match: "head.ry", rel: 1.0e-5, abs: 1.0e-4}   # [deg]
  - {match: "*", rel: 1.0e-5, abs: 1.0e-8}
