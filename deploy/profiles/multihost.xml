<?xml version="1.0" encoding="UTF-8"?>
<!--
  ugv_multihost: TEMPLATE for a run whose processes are spread over several
  hosts of one testbed network (e.g. plant/sensor + actuator on the vehicle,
  channel emulator and controller elsewhere). Fill in the placeholders per
  host before use (DdsParticipant refuses a file with a leftover "@...@";
  Fast DDS itself would send a DNS query for it as a host name).

    @HOST_IP@    this host's address on the testbed network (differs per host)
    @PEER_1_IP@  the testbed address of every host of the run, this one
    @PEER_2_IP@  included (it lets processes on the same host find each
    @PEER_3_IP@  other); add or remove <locator> blocks to match the hosts

  e.g.  sed -e 's/@HOST_IP@/10.42.0.2/' -e 's/@PEER_1_IP@/10.42.0.1/' \
            -e 's/@PEER_2_IP@/10.42.0.2/' -e 's/@PEER_3_IP@/10.42.0.3/' \
            deploy/profiles/multihost.xml > /tmp/ugv_multihost.xml

  * One UDPv4 transport whitelisted to @HOST_IP@: traffic uses the testbed
    interface only (no docker/VPN/other NICs); built-in transports are off.
  * Discovery is unicast only (metatraffic on @HOST_IP@, initial peers =
    every host), so nothing depends on IP multicast, which wireless links
    carry badly. Ports are derived from the domain id as in loopback.xml,
    so every host must open UDP 7400 + 250 * domain + [10..41] (participant
    ids 0..15) in its firewall.
  * Discovery announcements every 0.2 s and a 4 s lease (as loopback.xml,
    which says why), so a restarted process finds its peers within 0.2 s
    and the readers of a killed one stop holding back reliable writers
    after 4 s. Each announcement goes to the 16 ports of every initial peer
    and once more to each participant found: 17 datagrams of 0.5 kB (0.9 kB
    with DDS-Security) a peer host, five times a second.
  * Every process of the run must use this profile (Fast DDS 2.9 does not
    match whitelisted and non-whitelisted participants on one host), and
    ROS_DISCOVERY_SERVER must be unset.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ugv_udp_testbed</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>@HOST_IP@</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ugv_multihost">
      <rtps>
        <userTransports>
          <transport_id>ugv_udp_testbed</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>@HOST_IP@</address>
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
                <address>@HOST_IP@</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>@PEER_1_IP@</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>@PEER_2_IP@</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>@PEER_3_IP@</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
