<?xml version="1.0" encoding="UTF-8" ?>
<!-- Opt-in profile for a node set spread over several hosts:
     (select it with the node options profiles-file config/dds/profiles_multihost.xml
     and profile fcs_multihost; XML comments cannot hold their two dashes)
     UDPv4 only (no shared memory: peers are on other machines), standard SPDP
     multicast discovery on every interface.
     Where multicast does not get through (no multicast route, a switch or VPN
     that drops it, several interfaces), derive a unicast profile per host from
     this file: launch_scripts/multihost_profile.py with self ADDR and peer ADDR
     writes one with UDP bound to ADDR, discovery by unicast to the initial peers
     (this host and the peers) and no multicast locator, and these QoS profiles
     unchanged (tests/dds/test_multihost.py flies the set that way over a veth
     pair; see docs/multihost.md).
     Do not use it on a machine whose network you do not control. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fcs_udp</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (Linux caps them at net.core.wmem_max / rmem_max, on
             Debian 212992 unless raised): with the OS default, a recorder on the
             plant's host dropped up to a third of its datagrams in lockstep (RcvbufErrors,
             about 12000 datagrams a second), and samples lost in the last second of a run
             are never repaired (the writers are gone), so fcs_record count never ended. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="fcs_multihost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Same QoS as the local profile (see profiles.xml for why). -->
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
        <nackSupressionDuration><sec>0</sec><nanosec>20000000</nanosec></nackSupressionDuration>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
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
