# The programs started by hand beside a set, never by fcs_launch: declared here once, with
# the topics they write and read, for their DDS-Security identities and grants
# (fcs_launch security; launch_scripts/make_security.sh). Not a runnable set: fcs_launch
# check parses it, fcs_launch run refuses it. The sensor sources fcs_replay and
# fcs_sensor_publisher are declared in their own sets (replay, sensor_publisher).
set: tools
identities_only: true
description: operator and test tools, for their DDS-Security grants only
nodes:
  - name: fcs_echo          # prints one topic, whichever: may read every one
    role: monitor
    subscribes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate,
                 fcs/reference, fcs/actuators/command, fcs/controller/status, fcs/health, fcs/noise/faults]
  - name: fcs_topics        # lists every topic's publishers and rates
    role: monitor
    subscribes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate,
                 fcs/reference, fcs/actuators/command, fcs/controller/status, fcs/health, fcs/noise/faults]
  - name: fcs_top           # the live view of a set: every topic's publishers and rates, every node's health
    role: monitor
    subscribes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate,
                 fcs/reference, fcs/actuators/command, fcs/controller/status, fcs/health, fcs/noise/faults]
  - name: fcs_bridge        # the live view (Foxglove WebSocket protocol, dashboard): reads every topic, writes none
    role: monitor
    subscribes: [fcs/clock, fcs/plant/truth, fcs/sensors/clean, fcs/sensors/measured, fcs/estimate,
                 fcs/reference, fcs/actuators/command, fcs/controller/status, fcs/health, fcs/noise/faults]
  - name: fcs_fault         # switches the noise injector's faults: the only writer of fcs/noise/faults
    role: monitor
    fcs_options: false      # writes once and exits: no executor, no fcs/health report, so no grant for it
    publishes: [fcs/noise/faults]
  - name: fcs_intruder      # tests/dds/intruder.cpp: a valid identity that may only read fcs/health
    role: monitor
    fcs_options: false      # plain Fast DDS, not an fcs node: reports nothing on fcs/health
    subscribes: [fcs/health]
  - name: fcs_launch        # the launcher (fcs_launch run --secure DIR): knows its nodes from fcs/health
    role: monitor
    fcs_options: false      # it publishes nothing
    subscribes: [fcs/health]
