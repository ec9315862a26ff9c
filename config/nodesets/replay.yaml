# Replay of a recording as the sensor source (start_nodeset.sh --sensors replay:FILE):
#   fcs_launch run --set replay --var replay=RUN/rec/run.mcap --mode lockstep ...   (or a CSV recording's sensors_clean.csv)
set: replay
description: fcs_replay publishes a recording's fcs/sensors/clean; no plant
nodes:
  - name: fcs_reference_node
    publishes: [fcs/reference]
    subscribes: [fcs/clock]
  - name: fcs_noise_node
    publishes: [fcs/sensors/measured]
    subscribes: [fcs/sensors/clean, fcs/noise/faults]
  - name: fcs_ekf_node
    standby: true    # may run a hot standby beside it (fcs_launch run --standby)
    publishes: [fcs/estimate]
    subscribes: [fcs/sensors/measured]
  - name: fcs_controller_node
    standby: true    # may run a hot standby beside it (fcs_launch run --standby)
    args: [--ekf, "${ekf}"]
    publishes: [fcs/actuators/command, fcs/controller/status]
    subscribes: [fcs/sensors/measured, fcs/estimate, fcs/reference]
  - name: fcs_record
    role: monitor
    when: record
    restart: on-failure  # a monitor: its death never stops the flight; restarted (--respawn) it writes RECORD/restart-N/
    args: [--out, "${record}", --format, "${record_format}"]   # fcs_launch --record-format: mcap (default) or csv
    subscribes: [fcs/sensors/clean, fcs/sensors/measured, fcs/estimate, fcs/reference, fcs/actuators/command,
                 fcs/controller/status, fcs/health]
  - name: fcs_replay
    source: true
    args: ["${replay}", --expect, "${expect}"]
    publishes: [fcs/clock, fcs/sensors/clean]
    subscribes: [fcs/actuators/command]
external: [fcs/noise/faults]
