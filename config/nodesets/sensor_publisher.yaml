# examples/sensor_publisher as the sensor source: a real sensor publisher's stand-in, which
# publishes a CSV file at 200 Hz (realtime). Give your own file with --var csv=FILE:
#   fcs_launch run --set sensor_publisher --mode realtime [--var csv=FILE] ...
set: sensor_publisher
description: the example sensor publisher (plain Fast DDS, not an fcs node) feeds the set; no plant
vars:
  csv: ${set_dir}/../../examples/sensor_publisher/sample_flight.csv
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
  # Not an fcs node: it takes its own options only (fcs_options: false), and it ends when its
  # file does, which ends the run.
  - name: fcs_sensor_publisher
    exe: ../examples/sensor_publisher/fcs_example_sensor_publisher
    fcs_options: false
    source: true
    args: ["${csv}", --domain, "${domain}", --expect, "${expect_csv}"]
    publishes: [fcs/clock, fcs/sensors/clean]
external: [fcs/noise/faults]
