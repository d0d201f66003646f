# NBDL 15 g frontal (Ewing & Thomas 1972), the volunteers' mean head CG accelerations with
# their between-subject SD as the uncertainty, for `mjm diagnose`:
#   mjm diagnose cases/headneck/nbdl_15g.yaml --measured cases/headneck/reference/nbdl_15g_diagnose.yaml
# The window starts at 10 ms, where the SD is no longer zero.
description: NBDL 15 g frontal, head CG acceleration, mean and SD of 7 volunteers
channels:
  - {name: head_x_accel, file: shared:reference/nbdl_15g_frontal/head_xaccel.csv, time_column: time_ms,
     time_unit: ms, value_column: mean, sd_column: sd, unit: g, window: [10 ms, 250 ms],
     model: head.ax}
  - {name: head_z_accel, file: shared:reference/nbdl_15g_frontal/head_zaccel.csv, time_column: time_ms,
     time_unit: ms, value_column: mean, sd_column: sd, unit: g, window: [10 ms, 250 ms],
     model: head.az}
