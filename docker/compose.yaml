# The fcs DDS node set, one container per node (see docker/README.md).
#   docker compose -f docker/compose.yaml build
#   docker compose -f docker/compose.yaml up                      # realtime, FCS_DURATION s
#   FCS_MODE=lockstep docker compose -f docker/compose.yaml up    # the scenario, ends by itself
# Environment (all optional):
#   FCS_MODE          realtime (default) or lockstep
#   FCS_DURATION      realtime run length in s (default 20; 0: until stopped); lockstep ignores it
#   FCS_DOMAIN        DDS domain id 0..232 (default 0)
#   FCS_EKF           in (default) or out: what feeds the controller
#   FCS_EXPECT_EXTRA  more node names the plant waits for before step 0
#                     (fcs_record with the "record" profile)
#   FCS_RECORD_NAME   recording directory in the fcs_records volume (default latest)
#   FCS_IMAGE         image name (default fcs:latest)
#
# Local set (no profile): every container shares the network namespace and the
# IPC namespace of fcs_reference_node.
#  - network: the default DDS profile (fcs_local, config/dds/profiles.xml) talks
#    on 127.0.0.1 only, so the nodes must share one loopback. The owner has
#    network_mode none: the shared namespace holds loopback only, nothing is
#    reachable from or to the outside. One namespace also gives every node the
#    same addresses and hostname, which is how Fast DDS decides that a peer is on
#    the same host and may use shared memory.
#  - shared memory: Fast DDS SHM segments are files in /dev/shm, which Docker
#    mounts per IPC namespace; ipc shareable on the owner and service:fcs_reference_node on
#    the others give them one /dev/shm, sized by the owner's shm_size. This is
#    required: peers in one network namespace count as local, so Fast DDS sends
#    their data over SHM, which needs the same /dev/shm.
# Profile "multihost": the same five nodes on the host's network with the
# UDP-only profile config/dds/profiles_multihost.xml (fcs_multihost), to spread
# the set over machines; name the services to run on each host.
name: fcs

x-fcs-build: &fcs-build
  context: ..
  dockerfile: docker/Dockerfile

# SCHED_FIFO and mlockall for the realtime executor threads; without them a
# node logs that it runs SCHED_OTHER and carries on.
x-fcs-caps: &fcs-caps [SYS_NICE, IPC_LOCK]

services:
  # ------------------------------------------------------------ local set
  # Started first: it owns the network and IPC namespaces of the set.
  fcs_reference_node:
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: none
    ipc: shareable
    shm_size: 256m
    cap_add: *fcs-caps
    command: ["/fcs/build/nodes/fcs_reference_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}"]

  fcs_noise_node:
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: "service:fcs_reference_node"
    ipc: "service:fcs_reference_node"
    cap_add: *fcs-caps
    depends_on: [fcs_reference_node]
    command: ["/fcs/build/nodes/fcs_noise_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}"]

  fcs_ekf_node:
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: "service:fcs_reference_node"
    ipc: "service:fcs_reference_node"
    cap_add: *fcs-caps
    depends_on: [fcs_reference_node]
    command: ["/fcs/build/nodes/fcs_ekf_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}"]

  fcs_controller_node:
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: "service:fcs_reference_node"
    ipc: "service:fcs_reference_node"
    cap_add: *fcs-caps
    depends_on: [fcs_reference_node]
    command: ["/fcs/build/nodes/fcs_controller_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--ekf", "${FCS_EKF:-in}"]

  # Profile "record": every topic to CSV in the fcs_records volume. In realtime
  # it ends after FCS_DURATION like the nodes; in lockstep it runs until stopped
  # (docker compose stop fcs_record). Set FCS_EXPECT_EXTRA=fcs_record so that
  # the plant waits for it and it gets the run from step 0.
  fcs_record:
    profiles: [record]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: "service:fcs_reference_node"
    ipc: "service:fcs_reference_node"
    cap_add: *fcs-caps
    depends_on: [fcs_reference_node]
    volumes:
      - fcs_records:/records
    command: ["/fcs/build/nodes/fcs_record", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--out", "/records/${FCS_RECORD_NAME:-latest}"]

  # Last: it sends step 0 once every node named by --expect reports READY.
  # (A string command, not a list, so that an empty FCS_EXPECT_EXTRA adds no
  # argument at all.)
  fcs_plant_node:
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: "service:fcs_reference_node"
    ipc: "service:fcs_reference_node"
    cap_add: *fcs-caps
    depends_on: [fcs_reference_node, fcs_noise_node, fcs_ekf_node, fcs_controller_node]
    command: >-
      /fcs/build/nodes/fcs_plant_node --mode ${FCS_MODE:-realtime}
      --domain ${FCS_DOMAIN:-0} --duration ${FCS_DURATION:-20}
      --expect fcs_noise_node fcs_ekf_node fcs_controller_node fcs_reference_node ${FCS_EXPECT_EXTRA:-}

  # ------------------------------------------------------------ profile multihost
  # UDP only (no shared memory), multicast discovery on every interface of the
  # host: use it only on networks you control. No depends_on: the nodes may run
  # on other hosts, and the plant's --expect gate makes the start order
  # irrelevant. On each host: docker compose -f docker/compose.yaml
  #   --profile multihost up fcs_ekf_node_multihost ...
  fcs_reference_node_multihost:
    profiles: [multihost]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: host
    cap_add: *fcs-caps
    command: ["/fcs/build/nodes/fcs_reference_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--profiles-file", "/fcs/config/dds/profiles_multihost.xml", "--profile", "fcs_multihost"]

  fcs_noise_node_multihost:
    profiles: [multihost]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: host
    cap_add: *fcs-caps
    command: ["/fcs/build/nodes/fcs_noise_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--profiles-file", "/fcs/config/dds/profiles_multihost.xml", "--profile", "fcs_multihost"]

  fcs_ekf_node_multihost:
    profiles: [multihost]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: host
    cap_add: *fcs-caps
    command: ["/fcs/build/nodes/fcs_ekf_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--profiles-file", "/fcs/config/dds/profiles_multihost.xml", "--profile", "fcs_multihost"]

  fcs_controller_node_multihost:
    profiles: [multihost]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: host
    cap_add: *fcs-caps
    command: ["/fcs/build/nodes/fcs_controller_node", "--mode", "${FCS_MODE:-realtime}",
              "--domain", "${FCS_DOMAIN:-0}", "--duration", "${FCS_DURATION:-20}",
              "--profiles-file", "/fcs/config/dds/profiles_multihost.xml", "--profile", "fcs_multihost",
              "--ekf", "${FCS_EKF:-in}"]

  fcs_plant_node_multihost:
    profiles: [multihost]
    build: *fcs-build
    image: ${FCS_IMAGE:-fcs:latest}
    network_mode: host
    cap_add: *fcs-caps
    command: >-
      /fcs/build/nodes/fcs_plant_node --mode ${FCS_MODE:-realtime}
      --domain ${FCS_DOMAIN:-0} --duration ${FCS_DURATION:-20}
      --profiles-file /fcs/config/dds/profiles_multihost.xml --profile fcs_multihost
      --expect fcs_noise_node fcs_ekf_node fcs_controller_node fcs_reference_node ${FCS_EXPECT_EXTRA:-}

volumes:
  fcs_records: {}
