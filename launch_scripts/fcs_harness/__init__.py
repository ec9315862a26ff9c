"""Helpers shared by the Python tests (tests/) and benchmarks (bench/) of the node set.

    netns     private network namespaces, so that nothing started can send beyond loopback
    nodes     the node names; starting and stopping node processes by PID
    logs      waiting for a line in a log
    traces    reading recorded CSV traces; comparing their doubles bit for bit
    shm       Fast DDS shared-memory files: which exist, who holds them, removing leaked ones
    machine   what the machine did meanwhile (a control loop, CPU steal)
    npm       a test's npm folder installed from its committed lock file

It lives beside the launch scripts (launch_scripts/private_netns.sh is the shell side of
netns), not under tests/, so that bench/ needs nothing from tests/. Importers put
launch_scripts/ on sys.path first.
"""
