<?xml version="1.0" encoding="UTF-8"?>
<!--
  gaitcast "exo-labpc" profile TEMPLATE: two hosts, unicast discovery, no multicast at all.

  The exoskeleton's computer runs the encoder-bridge and the estimator (profile gaitcast_exo);
  the lab PC runs the prediction service and the controller clients (profile gaitcast_labpc).
  Placeholders, filled by deploy/profiles/render (Fast DDS 2.9 does not expand them itself):
    ${GAITCAST_EXO_IP}    the exoskeleton computer's address on the link to the lab PC
    ${GAITCAST_LABPC_IP}  the lab PC's address on that link
      deploy/profiles/render deploy/profiles/exo-labpc.xml -o /etc/gaitcast/exo-labpc.xml \
          -s GAITCAST_EXO_IP=192.168.10.2 -s GAITCAST_LABPC_IP=192.168.10.1
  The rendered file is the same on both hosts; each host's services name their own profile:
      FASTRTPS_DEFAULT_PROFILES_FILE=/etc/gaitcast/exo-labpc.xml  + profile gaitcast_exo|gaitcast_labpc

  Why it looks like this:
  - builtin transports off, one UDPv4 transport whitelisted to this host's link address: no
    socket on any other interface (Wi-Fi, the lab network, not even loopback), so same-host
    peers also talk through the link address (the kernel delivers it locally).
    Consequence (checked): a same-host peer whose transports are NOT restricted (a plain
    `fastdds discovery -l IP`, a program with default QoS) cannot reach these participants,
    because Fast DDS sends to a local address through 127.0.0.1. Give such programs this
    profile. (Whitelisting 127.0.0.1 as well fixes that but makes Fast DDS try every remote
    send through the loopback socket too: an EINVAL warning per packet.)
    No shared memory: Fast DDS 2.9 would send every same-host sample over both transports
    (see local.xml); UDP alone costs the exoskeleton's CPU less and leaves no /dev/shm files.
  - metatrafficUnicastLocatorList set explicitly: Fast DDS then opens no multicast listener
    and announces only unicast locators. initialPeersList lists both hosts (own host too, for
    same-host peers), so SPDP announcements go only there, never to 239.255.0.1.
  - Initial peers without a port reach participant ids 0..maxInitialPeersRange-1 on each host
    (Fast DDS default 4). 16 covers two services plus a dozen clients, recorders and tools per
    host; the cost is 16 small packets per host per announcement, only until matched.
  - Endpoint QoS is not repeated here: without gaitcast_<kind>_writer/reader profiles in the
    loaded file the services use the QoS built in code, which equals local.xml's (a test keeps
    them equal). Copy local.xml's data_writer/data_reader profiles in to override them.
  - non_blocking_send (G33, docs/method.md): a datagram that does not fit into the socket's send
    buffer is dropped (the reliable protocol repairs it) instead of blocking. The services write
    synchronously, so a blocking send on a stalled link (a Wi-Fi driver holding frames while it
    retries) would stop the estimator's 100 Hz loop.
  - sendBufferSize 4 MiB (G35): all of a participant's datagrams leave through one socket, to the
    other host and to same-host peers alike. On a stalled link the device queue holds the
    datagrams and each counts against the socket until sent; with Linux's default buffer
    (212992 bytes) the socket filled within about 2 s and the estimator's datagrams to its
    same-host bridge and observers, announcements included, were dropped as well: the bridge
    then dropped the estimator when its lease ran out and stopped sending it joint states. With
    4 MiB the device queue fills first and drops its own packets. The kernel caps the request at
    net.core.wmem_max: install exo-labpc.sysctl.conf (the services warn when it caps).
  - leaseDuration 3 s / announcements every 1 s (defaults 20 s / 3 s): a restarted or
    unplugged peer is noticed within seconds, which matters on a device worn by a person.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gaitcast_udp_exo</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <non_blocking_send>true</non_blocking_send>
        <interfaceWhiteList><address>${GAITCAST_EXO_IP}</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>gaitcast_udp_labpc</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <non_blocking_send>true</non_blocking_send>
        <interfaceWhiteList><address>${GAITCAST_LABPC_IP}</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="gaitcast_exo">
      <rtps>
        <name>gaitcast-exo</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_udp_exo</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
            <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <participant profile_name="gaitcast_labpc">
      <rtps>
        <name>gaitcast-labpc</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_udp_labpc</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
            <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
