<?xml version="1.0" encoding="UTF-8"?>
<!--
  gaitcast "discovery-server" profile TEMPLATE: two hosts, discovery through one Fast DDS
  Discovery Server instead of multicast or initial peers. No multicast at all.

  Placeholders, filled by deploy/profiles/render (Fast DDS 2.9 does not expand them itself):
    ${GAITCAST_EXO_IP}    the exoskeleton computer's address on the link to the lab PC
    ${GAITCAST_LABPC_IP}  the lab PC's address on that link
    ${GAITCAST_DS_IP}     where the discovery server listens (usually the lab PC's address)
      deploy/profiles/render deploy/profiles/discovery-server.xml -o /etc/gaitcast/discovery-server.xml \
          -s GAITCAST_EXO_IP=192.168.10.2 -s GAITCAST_LABPC_IP=192.168.10.1 -s GAITCAST_DS_IP=192.168.10.1

  The server (port 11811, server id 0), on the host owning GAITCAST_DS_IP, with its own
  sockets on that one address too (deploy/systemd does this):
      fastdds discovery -x gaitcast_ds_server@/etc/gaitcast/discovery-server.xml
  or, on a host without gaitcast participants (see below), as in the Fast DDS documentation:
      fastdds discovery -i 0 -l 192.168.10.1 -p 11811
  Clients: services on the exoskeleton use profile gaitcast_ds_exo, those on the lab PC
  gaitcast_ds_labpc. A program without our profiles can join by ROS_DISCOVERY_SERVER=IP:11811
  (Fast DDS 2.9 then turns its SIMPLE discovery into a client; its transports stay whatever
  its own QoS says, so whitelist them too).

  Why:
  - the server knows every participant; each client sends discovery only to the server
    (CLIENT: the server forwards only what matches the client's endpoints), so discovery
    traffic grows with matches, not with participants squared. Useful with many controllers,
    or across routers where multicast does not pass. The server is a single point of failure
    for discovery (not for data, which flows peer to peer): run it under systemd.
  - transports as in exo-labpc.xml: builtin off, UDPv4 whitelisted to the host's link
    address, explicit unicast locators (no multicast listener), no shared memory.
  - Run the server with gaitcast_ds_server (the -x form above) wherever gaitcast participants
    run on the same host. The plain `fastdds discovery -i 0 -l IP -p 11811` server has
    unrestricted transports and answers same-host clients through 127.0.0.1, where these
    whitelisted clients do not listen (checked: the lab PC's clients never registered with a
    plain server beside them). The plain form is fine on a host of its own.
  - The server's GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 is the one `fastdds discovery
    -i 0` uses ("DS" + id 0 + "_EPROSIMA"); clients must name exactly that prefix.
  - Endpoint QoS: as in exo-labpc.xml, the code's built-in QoS (= local.xml's).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gaitcast_ds_udp_exo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>${GAITCAST_EXO_IP}</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>gaitcast_ds_udp_labpc</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>${GAITCAST_LABPC_IP}</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>gaitcast_ds_udp_server</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>${GAITCAST_DS_IP}</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="gaitcast_ds_exo">
      <rtps>
        <name>gaitcast-exo</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_ds_udp_exo</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>${GAITCAST_DS_IP}</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- How often a client that has not reached the server yet retries (default 450 ms). -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${GAITCAST_EXO_IP}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <participant profile_name="gaitcast_ds_labpc">
      <rtps>
        <name>gaitcast-labpc</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_ds_udp_labpc</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>${GAITCAST_DS_IP}</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${GAITCAST_LABPC_IP}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <!-- For `fastdds discovery -x gaitcast_ds_server@FILE`: the server itself, with its sockets
         on GAITCAST_DS_IP only (plain `fastdds discovery -l IP` uses the builtin transports). -->
    <participant profile_name="gaitcast_ds_server">
      <rtps>
        <name>gaitcast-discovery-server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_ds_udp_server</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${GAITCAST_DS_IP}</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${GAITCAST_DS_IP}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
