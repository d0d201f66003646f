# NBDL 15 g frontal (Ewing & Thomas 1972): the volunteers' mean head rotation, head CG
# accelerations and head displacement relative to T1, with their between-subject SD as the
# uncertainty, for `mjm diagnose` (the head rotation from the quaternion: it passes 90 deg in the
# anatomical neck, where the Cardan angle turns back):
#   mjm diagnose cases/headneck/anatomical_nbdl_15g.yaml \
#       --measured cases/headneck/reference/nbdl_15g_diagnose_kinematics.yaml
# The window starts at 10 ms, where every SD is no longer zero. Same channels as
# reference/nbdl_15g.yaml (mjm compare).
description: NBDL 15 g frontal, head rotation, acceleration and displacement, mean and SD of 7 volunteers
# Fitted on the even tenths of the window and held out on the odd (24 ms blocks): the response is
# a transient whose first half (10-130 ms) ends before the head has turned much (its peak at
# 166 ms), so a fit on it cannot see an effect of the large rotations, and the halves' held-out
# error judges an extrapolation (session 30: with halves a lighter head, 2.65 kg, was named; with
# blocks a flexion limit shared by the levels is, the head's mass 3.49 kg as the runner-up).
split_blocks: 10
channels:
  - {name: head_rotation, file: shared:reference/nbdl_15g_frontal/head_yrotdisp.csv,
     time_column: time_ms, time_unit: ms, value_column: mean, sd_column: sd, unit: deg,
     window: [10 ms, 250 ms], model: {column: head, twist: y}}
  - {name: head_x_accel, file: shared:reference/nbdl_15g_frontal/head_xaccel.csv, time_column: time_ms,
     time_unit: ms, value_column: mean, sd_column: sd, unit: g, window: [10 ms, 250 ms],
     model: head.ax}
  - {name: head_z_accel, file: shared:reference/nbdl_15g_frontal/head_zaccel.csv, time_column: time_ms,
     time_unit: ms, value_column: mean, sd_column: sd, unit: g, window: [10 ms, 250 ms],
     model: head.az}
  - {name: head_x_disp, file: shared:reference/nbdl_15g_frontal/head_xdisp.csv,
     time_column: time_ms, time_unit: ms, value_column: mean, sd_column: sd, unit: mm,
     window: [10 ms, 250 ms], model: {column: head.x, minus: T1.x, zero_start: true}}
  - {name: head_z_disp, file: shared:reference/nbdl_15g_frontal/head_zdisp.csv,
     time_column: time_ms, time_unit: ms, value_column: mean, sd_column: sd, unit: mm,
     window: [10 ms, 250 ms], model: {column: head.z, minus: T1.z, zero_start: true}}
