# The simulated plant: the default set (start_nodeset.sh --sensors plant).
#   fcs_launch run --set sim --mode lockstep|realtime [--ekf in|out] [--record DIR] ...
# The format: docs/node-sets.md. To fly your own sensor source instead of the plant,
# use the set external (or sensor_publisher), or copy this file and change its source.
set: sim
description: 6-DOF plant simulator, noise injector, EKF, controller, reference; the recorder with --record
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
    subscribes: [fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate, fcs/reference,
                 fcs/actuators/command, fcs/controller/status, fcs/health]
  # The live view (fcs_launch run --view, start_nodeset.sh --view): fcs_bridge serves the dashboard
  # and Foxglove's WebSocket protocol on http://127.0.0.1:8765/ (docs/live-view.md). It only reads;
  # the source does not wait for it, and its death never stops the flight.
  - name: fcs_bridge
    role: monitor
    when: view
    restart: on-failure
    args: [--sched, other]  # a viewer: no SCHED_FIFO thread beside the flight nodes' executors
    subscribes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate, fcs/reference,
                 fcs/actuators/command, fcs/controller/status, fcs/health, fcs/noise/faults]
  # The sensor source: started last; it sends step 0 once every node above is READY.
  - name: fcs_plant_node
    source: true
    args: [--expect, "${expect}"]
    publishes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean]
    subscribes: [fcs/actuators/command]
# fcs_fault (a tool, started by hand) switches the noise injector's faults.
external: [fcs/noise/faults]
