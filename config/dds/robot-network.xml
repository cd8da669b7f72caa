<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for a robot and the machines that watch or steer it (an example; adapt the
     names and addresses). Use it on every machine by exporting
       CYCLONEDDS_URI=file:///path/to/robot-network.xml
     for quadmpc, quadmpc-ctl and ROS 2 alike (ROS 2's rmw_cyclonedds_cpp reads the same
     variable), and give all of them the same domain id (ROS_DOMAIN_ID, quadmpc-ctl --domain).

     Layout assumed here:
       - the robot's computer talks to the team over a wired link, interface eth0, address
         192.168.123.10 (a dedicated subnet keeps DDS traffic off the office network);
       - operators' laptops sit on the same subnet (192.168.123.0/24);
       - Wi-Fi drops multicast packets freely, so discovery is unicast to known peers.

     The allow-list: <Interfaces> keeps DDS on the robot link only, and <Peers> is where
     discovery is sent. Cyclone does not drop packets from an unlisted machine by itself; DDS
     Security (tools/keys/README.md) refuses any participant without the robot's certificates,
     and config/dds/robot-firewall.nft drops DDS packets from machines not listed here. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- "any": the same settings for every domain id. -->
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- Only the robot link: DDS must not wander onto Wi-Fi or docker bridges. On a
             laptop, name its interface on the robot subnet instead (e.g. enp0s31f6). -->
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <!-- Multicast for discovery only; user data goes unicast (cheaper on switches and Wi-Fi).
           Set to false and rely on <Peers> below on networks that drop multicast. -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- Stay below the 1500-byte Ethernet MTU so no sample needs IP fragmentation. -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <!-- Unicast discovery to machines known to take part. Listing them keeps discovery
           working when multicast is off or lost. -->
      <Peers>
        <Peer address="192.168.123.10"/>  <!-- robot -->
        <Peer address="192.168.123.20"/>  <!-- operator laptop -->
      </Peers>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Processes per machine that may join (daemon, ctl, ROS 2 nodes...): unicast discovery
           probes this many ports on each peer, so keep it modest. -->
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <!-- Larger socket receive buffer: joint_states and plan arrive at 100 Hz or more and a
           burst must not be dropped by the kernel. Raise net.core.rmem_max to match. -->
      <SocketReceiveBufferSize min="4MB"/>
    </Internal>
    <Tracing>
      <!-- "warning" keeps the log quiet; use "config" once to see which settings took effect,
           or "finest" when chasing a discovery problem. -->
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
