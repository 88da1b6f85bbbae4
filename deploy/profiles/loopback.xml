<?xml version="1.0" encoding="UTF-8"?>
<!--
  ugv_loopback: the project default. Every participant of a run lives on this
  host and all RTPS traffic (discovery and data) stays on 127.0.0.1.

  * One UDPv4 transport, whitelisted to 127.0.0.1; the built-in transports
    (UDPv4 on every interface + shared memory) are disabled, so nothing is
    bound to or sent from another interface and nothing is put in /dev/shm.
  * Discovery is unicast: each participant listens for metatraffic on
    127.0.0.1 only and announces itself to the initial peer 127.0.0.1. The
    ports are left out on purpose: Fast DDS fills them in from the domain id
    (7400 + 250 * domain + ...), so domains stay isolated and no multicast
    locator (239.255.0.1) is ever used.
  * maxInitialPeersRange 16: announcements go to the well-known ports of
    participant ids 0..15 of the domain on this host, i.e. up to 16
    participants per domain discover each other (the default, 4, is too few
    for the four processes plus tools).

  * Discovery announcements every 0.2 s and a 4 s lease (Fast DDS: 3 s,
    20 s). A new participant's peers answer its first announcement at once,
    but Fast DDS 2.9 can lose those answers (they come back within a
    millisecond, before it listens: seen in a capture of a restart over
    netns hosts), and a peer that knows it does not answer again: the new
    one hears each peer at that peer's next announcement. So a restarted
    process finds its peers within 0.2 s (1 s announcements: up to 1 s), and
    the readers of a killed one stop holding back reliable writers after 4 s.
  Every process of a run must use this same profile: Fast DDS 2.9 does not
  match a loopback-whitelisted participant with a non-whitelisted one on the
  same host (fixed upstream only in later releases).
  Do not set ROS_DISCOVERY_SERVER: Fast DDS 2.9 then silently turns every
  SIMPLE-discovery participant, this one included, into a discovery client.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ugv_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ugv_loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>ugv_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>200000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
