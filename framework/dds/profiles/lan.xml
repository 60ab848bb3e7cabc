<?xml version="1.0" encoding="UTF-8"?>
<!-- alight's ground-link profile (docs/ground.md): one named interface, unicast discovery
     through initial peers, no multicast (radios and Wi-Fi handle it badly), no shared
     memory. Copy it and edit the addresses marked EDIT, then name it on the vehicle in the
     graph (dds_profile="my-lan.xml") or on the command line (docs/ground.md), and on the
     ground laptop with
         FASTRTPS_DEFAULT_PROFILES_FILE=my-lan.xml alight-ground list
     192.0.2.x (TEST-NET-1) are placeholders that route nowhere. Fast DDS 2.9 whitelists
     interfaces by address: give the address of the interface of the ground link (e.g. the
     one `ip -4 addr show wlan0` prints). A discovery server instead of initial peers is
     shown, commented out, at the end. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>alight_udp_link</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>192.0.2.10</address>  <!-- EDIT: this machine's address on the ground link -->
      </interfaceWhiteList>
      <maxMessageSize>1400</maxMessageSize>  <!-- below the link's MTU: no IP fragmentation -->
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="alight_lan" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>alight_udp_link</transport_id>
      </userTransports>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>192.0.2.10</address></udpv4></locator>  <!-- EDIT: as above -->
      </defaultUnicastLocatorList>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>192.0.2.10</address></udpv4></locator>  <!-- EDIT: as above -->
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <!-- EDIT: the other end's address (the vehicle's on the laptop, the laptop's on
               the vehicle); one locator per peer. -->
          <locator><udpv4><address>192.0.2.20</address></udpv4></locator>
        </initialPeersList>
        <!-- A discovery server instead (run `fastdds discovery -i 0 -l 192.0.2.20 -p 11811`
             on the laptop), replacing discovery_config and initialPeersList above:
        <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>192.0.2.20</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
        </discovery_config>
        -->
      </builtin>
    </rtps>
  </participant>
</profiles>
