<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration for the HIL rig and hil-monitor on one host: loopback only, no
  multicast, unicast discovery through 127.0.0.1. Select it with
    export CYCLONEDDS_URI=file:///abs/path/config/dds-loopback.xml
  or hil-monitor --dds-config FILE (TelemetryPublisher::use_dds_config in code).
  - ParticipantIndex auto is required: without it a unicast-only setup never matches, silently.
  - MaxAutoParticipantIndex bounds how many participants can run on this host at once (the
    default of 9 is too small for parallel tests: rig, monitor, test tools).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
