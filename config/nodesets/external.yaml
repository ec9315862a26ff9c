# External sensors: no source in the set; your own publisher provides fcs/sensors/clean and
# fcs/clock (start_nodeset.sh --sensors external; docs/real-sensors.md). Start it after this:
#   fcs_launch run --set external --mode realtime ...
set: external
description: noise injector, EKF, controller, reference; the sensor source is yours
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
external: [fcs/sensors/clean, fcs/clock, fcs/noise/faults]
