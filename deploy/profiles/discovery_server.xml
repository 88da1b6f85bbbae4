<?xml version="1.0" encoding="UTF-8"?>
<!--
  ugv_ds_client: every process is a CLIENT of one Fast DDS discovery server,
  started beforehand with (fastdds-tools)

      fastdds discovery -i 0 -l 127.0.0.1 -p 11811

  Discovery then goes through the server only (no multicast, no initial
  peers); data still flows directly between the processes.

  As shipped, everything is on this host: server at 127.0.0.1:11811, this
  participant on 127.0.0.1 only. For processes on several hosts, start the
  server with -l <server ip> -p <port> and, per host, replace
    * 127.0.0.1 in <interfaceWhiteList>, <defaultUnicastLocatorList> and
      <metatrafficUnicastLocatorList> with this host's testbed address,
    * the <RemoteServer> <address>/<port> with the server's -l / -p.
  and give the server this host's copy too, with -x ugv_ds_server@<copy>.

  ugv_ds_server: the server's transport, the clients' one (UDPv4 only, same
  whitelist). Needed when a client runs on the server's host with a
  non-loopback address: a server without a whitelist rewrites a client
  locator that is one of its own addresses to 127.0.0.1, where that client
  does not listen, and the client is never discovered (Fast DDS 2.9). With
  -x the server also stays out of /dev/shm.

  * RemoteServer prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 is the GUID
    prefix `fastdds discovery -i 0` uses; for -i N the third byte is N
    (-i 1 -> 44.53.01.5f...).
  * The domain id plays no part in discovery-server discovery: runs that
    must not see each other need different servers (ports).
  * The explicit unicast locators matter: without them Fast DDS 2.9 also
    gives a CLIENT the default multicast metatraffic locator and joins
    239.255.0.1 on every interface.
  * The server itself uses the default transports, SHM included: a killed
    server leaves fastrtps_* files in /dev/shm; `fastdds shm clean` removes
    the ones no live process uses.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ugv_udp_ds</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ugv_ds_client">
      <rtps>
        <userTransports>
          <transport_id>ugv_udp_ds</transport_id>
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
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="ugv_ds_server">
      <rtps>
        <userTransports>
          <transport_id>ugv_udp_ds</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
