<?xml version="1.0" encoding="UTF-8"?>
<!--
  gaitcast "local" profile: every process on this host, all DDS traffic on loopback.

  Use it with  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/local.xml  (Fast DDS 2.9 reads only
  that variable or ./DEFAULT_FASTRTPS_PROFILES.xml) or the services' profiles_file setting, and
  participant profile "gaitcast_local". Services given no participant profile build the same
  participant QoS in code (common/dds/participant.cpp), and the endpoint QoS below is mirrored
  in common/dds/endpoint_qos.cpp; tests/integration/test_profiles.cpp keeps them equal.

  Why loopback only: this kind of machine has a routed interface, and a participant with
  default QoS multicasts discovery on every interface. Builtin transports are therefore off;
  UDPv4 is whitelisted to 127.0.0.1, so its unicast locators, its membership of the SPDP
  multicast group 239.255.0.1 and its send sockets are all on lo (checked with tcpdump: nothing
  on eth0, and /proc/net/igmp shows the group joined on lo only). Shared memory is there for
  same-host peers. Networked deployments use the exo-labpc / discovery-server profiles.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gaitcast_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>gaitcast_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default profile too, so a tool that creates a participant with default QoS from this
         file (e.g. a user's subscriber) stays on loopback as well. -->
    <participant profile_name="gaitcast_local" is_default_profile="true">
      <rtps>
        <name>gaitcast</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gaitcast_udp_loopback</transport_id>
          <transport_id>gaitcast_shm</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- UDP only. Fast DDS 2.9 with both transports sends every user sample to a same-host
         reader over shared memory AND over UDP (the reader drops the duplicate); measured on
         this machine at 5 kHz: writer+reader CPU 1.49 s per 3 s with both, 0.92 s UDP only,
         0.98 s shared memory only. No /dev/shm files either. -->
    <participant profile_name="gaitcast_local_udp">
      <rtps>
        <name>gaitcast</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gaitcast_udp_loopback</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Common to every writer below:
         publishMode SYNCHRONOUS: write() sends in the caller's thread (lowest latency).
         data_sharing OFF: keyed types cannot use it, and it would add /dev/shm segments.
         heartbeatPeriod 100 ms (default 3 s): a lost reliable sample is repaired quickly.
         All history is KEEP_LAST: a slow reader never blocks a writer's control loop. -->

    <!-- sensor: gaitcast/joint_state, 100-500 Hz per subject. Best effort: a retransmitted
         encoder sample would arrive after its successor and be useless. The reader keeps 8
         per subject so a briefly delayed listener thread loses nothing. -->
    <data_writer profile_name="gaitcast_sensor_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_sensor_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- estimate: gaitcast/gait_state and gaitcast/gait_events, one sample per estimator step.
         Reliable: the prediction service and controllers should see every step. -->
    <data_writer profile_name="gaitcast_estimate_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_estimate_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- request: gaitcast/horizon/request. Volatile: the client waits until its request
         writer has matched the service before sending. The service's reader is deep because
         all clients share one (unkeyed) instance. -->
    <data_writer profile_name="gaitcast_request_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- reply: gaitcast/horizon/reply, read through a content filter client_id = '<id>'.
         Transient local: discovery is asymmetric, so the service may answer before its reply
         writer has matched the client's reader; the reply is then delivered on matching. -->
    <data_writer profile_name="gaitcast_reply_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_reply_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- status: gaitcast/service_status, ~1 Hz per service instance. Transient local keep
         last 1 per (service, instance): a monitor started later sees every service at once. -->
    <data_writer profile_name="gaitcast_status_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_status_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- event: gaitcast/sensed_events, foot-sensor gait events, a few per stride. Reliable:
         each one corrects the phase. Volatile: a late-joining estimator must not replay old
         events. The writer keeps 8 per subject (a second of events), the reader 16. -->
    <data_writer profile_name="gaitcast_event_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="gaitcast_event_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
