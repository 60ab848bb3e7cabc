<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS as the interoperability test runs it (CYCLONEDDS_URI): UDP on 127.0.0.1
     only, no multicast, unicast discovery through 127.0.0.1 (a participant index of its
     own, so that Fast DDS's initial peers reach it at the well-known ports, and the first
     twenty indices probed for Fast DDS's participants), no shared memory: what
     framework/dds/profiles/loopback.xml is for Fast DDS. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
