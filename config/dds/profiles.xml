<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS 2.9 profiles of the fcs node set.
     fcs_local (the default) is local-only: shared memory plus UDPv4 restricted to
     127.0.0.1 (interfaceWhiteList), so no packet leaves loopback. Discovery (SPDP):
     the nodes announce themselves by unicast to the 127.0.0.1 initial peers, so they
     find each other even where lo has no MULTICAST flag (the Linux default), and they
     also listen on the standard SPDP multicast group 239.255.0.1 (port 7400 + 250 x
     domain), joined on lo only (the whitelist pins it to 127.0.0.1). A participant of
     another DDS implementation on the same host (Cyclone DDS, ROS 2 tools) announces
     itself there and every node answers it by unicast, so it discovers the set: it
     needs lo with multicast on and to use interface lo (docs/discovery.md;
     tests/dds/test_cyclone_interop.py). fcs_local_udp: the same without shared memory.
     fcs_local_unicast: the unicast-only discovery of before (nothing joined or sent on a
     multicast group; another vendor then needs a unicast configuration).
     The multi-host profile is separate and opt-in: config/dds/profiles_multihost.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fcs_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>fcs_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- initial peers probe participant ids 0..N-1 on 127.0.0.1: room for the
             five nodes plus monitors and tools -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!-- No defaultUnicastLocatorList: with one (UDP 127.0.0.1) all user data went over UDP and
         the SHM transport carried nothing. Without it, SHM and the whitelisted UDP transport
         each make their own locators: data between local participants goes over shared
         memory, UDP stays on 127.0.0.1. -->
    <participant profile_name="fcs_local" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_shm</transport_id>
          <transport_id>fcs_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- A node that restarts must be found fast (rejoin within 1 s): announce every
               0.25 s (default 3 s; a lost first exchange waited for the next announcement,
               up to 3 s) and 10 times at 50 ms after start; a dead node is forgotten after 5 s. -->
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <!-- The standard SPDP multicast locator (port 0 becomes 7400 + 250 x domain), joined
               on the whitelisted 127.0.0.1 only: another vendor's participant announces itself
               there, and each node answers it by unicast on 127.0.0.1. -->
          <metatrafficMulticastLocatorList>
            <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
          </metatrafficMulticastLocatorList>
          <!-- The nodes announce themselves by unicast to 127.0.0.1 (participant ids 0..31,
               maxInitialPeersRange), not to the group: Fast DDS 2.9 expands a port-0 initial peer
               to those unicast ports even for a multicast address, and a fixed port would be
               domain 0's only (docs/discovery.md: what that means for a restarted node). -->
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- fcs_local without shared memory (UDP on 127.0.0.1 only), for sets that restart
         nodes (start_nodeset.sh, option respawn): a node restarted after kill -9 takes over the
         dead one's shared-memory port only after a 1 s health check of the dead listener,
         so it rejoined after 2 s; over UDP it rejoins in well under 1 s. Lockstep speed is
         the same over UDP (PERFORMANCE.md). -->
    <participant profile_name="fcs_local_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- A node that restarts must be found fast (rejoin within 1 s): announce every
               0.25 s (default 3 s; a lost first exchange waited for the next announcement,
               up to 3 s) and 10 times at 50 ms after start; a dead node is forgotten after 5 s. -->
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <!-- The standard SPDP multicast locator (port 0 becomes 7400 + 250 x domain), joined
               on the whitelisted 127.0.0.1 only: another vendor's participant announces itself
               there, and each node answers it by unicast on 127.0.0.1. -->
          <metatrafficMulticastLocatorList>
            <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
          </metatrafficMulticastLocatorList>
          <!-- The nodes announce themselves by unicast to 127.0.0.1 (participant ids 0..31,
               maxInitialPeersRange), not to the group: Fast DDS 2.9 expands a port-0 initial peer
               to those unicast ports even for a multicast address, and a fixed port would be
               domain 0's only (docs/discovery.md: what that means for a restarted node). -->
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- fcs_local with unicast discovery only (the default before issue 11): no multicast
         locator, nothing sent to or joined on a multicast group, on any interface. Fast DDS
         nodes still find each other (initial peers 127.0.0.1); a participant of another
         vendor with its default, multicast discovery does not: Cyclone DDS 0.10.2 on lo found
         0 participants of a running set. One configured for unicast (peer 127.0.0.1,
         participant index auto) does (docs/discovery.md). For hosts that want no multicast
         at all, even on lo. -->
    <participant profile_name="fcs_local_unicast">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_shm</transport_id>
          <transport_id>fcs_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- the discovery timings of fcs_local (fast rejoin) -->
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- State topics: RELIABLE, KEEP_LAST 1000 (5 s at 200 Hz). KEEP_LAST never blocks
         the writer, so a slow monitor cannot stall the control loop; the depth lets a
         monitor or recorder lag up to 5 s without losing a sample. With depth 16 a
         recorder busy formatting CSV lost truth samples (nothing paces fcs/plant/truth
         in lockstep). Memory grows only with samples actually outstanding.
         Data-sharing OFF (Fast DDS turns it on by default whatever the transport):
         with it on, a participant joining a running set made unrelated readers stop
         receiving (6 of 11 lockstep runs stalled); off, 0 of 8, at the same speed.
         Shared memory is still used, as the SHM transport.
         Writers are TRANSIENT_LOCAL: a reader that asks for it (fcs_lockstep_reader)
         also gets the samples written before it matched, up to the depth. In lockstep
         that makes the start race-free: with VOLATILE a node could publish step 0 after
         one of its subscribers had matched it but before it had matched that subscriber,
         and the set waited forever (seen in 6 of 30 starts under load). Realtime
         consumers and monitors read VOLATILE (fcs_state_reader): live samples only, never
         a burst of old ones.
         Heartbeats every 100 ms: across hosts (profiles_multihost.xml, UDP) a recorder
         that lost datagrams in the last second of a lockstep run never got them again
         with the default 3 s (its writers had exited after waiting 1 s for
         acknowledgements), and fcs_record count never ended (tests/dds/test_multihost.py). -->
    <data_writer profile_name="fcs_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
        <!-- the whole history allocated up front: no payload-pool growth while flying -->
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>1000</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <!-- heartbeat every 100 ms (Fast DDS default: 3 s): a reader that lost a sample asks
           for it again within 0.1 s, also after the writer's last sample, while the node
           waits (at most 1 s) for acknowledgements before it exits -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <!-- NACKs for a sample sent less than 20 ms ago are ignored (default 0): with 0, every
             sample to every reader restarted the reader's nack-suppression timer and woke
             Fast DDS's timed-event thread (17 to 25 % of each node's CPU). A timer already
             running is not restarted, so the thread now wakes at most once per 20 ms per
             reader. A lost sample is still asked for on the next heartbeat (100 ms) and
             sent again. Lockstep 1.39x faster, CPU per step 0.62x; realtime CPU per
             vehicle-step 0.90x, chain p99 0.91x (docs/perf/profile.md). -->
        <nackSupressionDuration><sec>0</sec><nanosec>20000000</nanosec></nackSupressionDuration>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
        <!-- No heartbeat on every sample: Fast DDS 2.9 piggybacks one on each write once the
             history is full (after 1000 samples), and every reader then answers each sample
             with an ACKNACK through its timed-event thread. The 100 ms periodic heartbeat
             still repairs a lost sample. Lockstep 1.12x faster, CPU per step 0.85x
             (docs/perf/profile.md). -->
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
    </data_writer>
    <data_reader profile_name="fcs_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="fcs_lockstep_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
