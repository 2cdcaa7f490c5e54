<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Loopback-only Fast DDS profile for mooring_ros tests, the demo and benchmarks.
  The builtin transports are off; the participant uses shared memory and UDPv4 restricted to
  127.0.0.1, so no packet leaves the machine. Use it with
    FASTRTPS_DEFAULT_PROFILES_FILE=<this file> ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mooring_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mooring_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mooring_ros_loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>mooring_shm</transport_id>
          <transport_id>mooring_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
