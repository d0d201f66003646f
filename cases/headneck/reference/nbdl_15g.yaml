# NBDL 15 g frontal sled, 7 human volunteers (Ewing & Thomas 1972; per-subject traces as
# distributed with ARCGen, see README.md here), mapped to the outputs of
# cases/headneck/nbdl_15g.yaml. The model's head body frame is at the head centre of gravity;
# accelerations are in the laboratory (world) frame, displacements relative to T1 (the sled
# reference in the data) from their initial values.
description: NBDL 15 g frontal, head response
channels:
  - name: head_rotation
    file: shared:reference/nbdl_15g_frontal/head_yrotdisp.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: deg
    window: [0 ms, 250 ms]
    model: {column: head, twist: y}   # rotation about y from the quaternion, rad
  - name: head_x_accel
    file: shared:reference/nbdl_15g_frontal/head_xaccel.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: g
    window: [0 ms, 250 ms]
    model: {column: head.ax}
  - name: head_z_accel
    file: shared:reference/nbdl_15g_frontal/head_zaccel.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: g
    window: [0 ms, 250 ms]
    model: {column: head.az}
  - name: head_ang_accel
    file: shared:reference/nbdl_15g_frontal/head_yrotaccel.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: rad/s^2
    window: [0 ms, 250 ms]
    model: {column: head.alphay}
  - name: head_x_disp
    file: shared:reference/nbdl_15g_frontal/head_xdisp.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: mm
    window: [0 ms, 250 ms]
    model: {column: head.x, minus: T1.x, zero_start: true}
  - name: head_z_disp
    file: shared:reference/nbdl_15g_frontal/head_zdisp.csv
    time_column: time_ms
    time_unit: ms
    subject_prefix: subject_
    unit: mm
    window: [0 ms, 250 ms]
    model: {column: head.z, minus: T1.z, zero_start: true}
paths:   # the head's trajectory relative to T1 (x forward, z up)
  - {name: head_trajectory, x: head_x_disp, y: head_z_disp}
