<?xml version="1.0" encoding="UTF-8"?>
<!--
  Vantage DDS profiles: REAL MULTI-HOST UDP (opt-in, never the default).

  WARNING: this profile uses the Fast DDS default transports (UDPv4 on EVERY network
  interface, plus shared memory) and multicast discovery: every participant sends SPDP
  multicast (239.255.0.1:7400 + 250 * domain) out of every interface of the machine, and
  data to any peer it discovers. Use it only on a network meant for the robots, e.g.

    VANTAGE_DDS_PROFILE=deploy/profiles/udp-multihost.xml vantage_agent ...

  on every host of the mission (same domain id everywhere; see deploy/README.md). Where
  multicast does not pass between the hosts, add the other hosts as initial peers (see the
  commented block below). To keep the traffic to one interface, add a transport descriptor
  with an interfaceWhiteList of that interface's address instead of the built-in
  transports.

  Profile names are those of localhost.xml (the Bus requires them all):
    participant:   vantage.participant
    per topic T:   vantage.T.writer / vantage.T.reader
  The topic profiles are identical to localhost.xml (a test compares them); only the
  participant differs. The Bus forces the participant lease to 1 s (announced every
  0.25 s) whatever this file says.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <participant profile_name="vantage.participant">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- Without multicast between the hosts, list every host as an initial peer:
          <initialPeersList>
            <locator><udpv4><address>192.168.1.10</address></udpv4></locator>
            <locator><udpv4><address>192.168.1.11</address></udpv4></locator>
          </initialPeersList>
          -->
        </builtin>
        <!-- Default (built-in) transports: UDPv4 on every interface + shared memory. -->
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- ===== BEGIN TOPIC PROFILES: identical in every Vantage profile file ===== -->
    <!-- Every endpoint is reliable; max_samples / max_instances 0 = unlimited (the Fast DDS
         default of 10 instances would cap the number of robots and targets). -->

    <!-- robot_description: agent -> planner, world, agents: the latest description of every robot, also for late joiners. -->
    <data_writer profile_name="vantage.robot_description.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.robot_description.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- observations: agent -> planner, world, agents: one sample per robot per step; nothing may be lost.
         Transient-local like every topic: a sample written before a reader has matched (a
         process that starts late, discovery still running) still reaches it, so lockstep never
         waits on a lost first sample. Keep-all, so that the whole mission's history is there
         for a planner that is restarted mid-run: it rebuilds its filter from it
         (docs/protocol.md, "Planner failover"). Resource limit: 100000 samples per robot,
         i.e. missions of up to 100000 steps; beyond that the writer drops its oldest
         acknowledged sample for each new one (it never blocks on a reader that keeps up), and a
         planner restarted then cannot rebuild the filter, so it does not take over. The
         readers take every sample as it arrives; a late reader receives the history at once. -->
    <data_writer profile_name="vantage.observations.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.observations.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- plan: planner -> agents, world: deep history per robot. -->
    <data_writer profile_name="vantage.plan.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.plan.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- targets: planner (or agents) -> world, agents: the latest fused state per source, also for late joiners. -->
    <data_writer profile_name="vantage.targets.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.targets.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- clock: world -> all: the latest tick, also for late joiners. -->
    <data_writer profile_name="vantage.clock.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.clock.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- truth: world -> agents (simulation only): one instance per target, also for late joiners. -->
    <data_writer profile_name="vantage.truth.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.truth.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- done: agent -> world: one sample per robot per step; nothing may be lost. -->
    <data_writer profile_name="vantage.done.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vantage.done.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- ===== END TOPIC PROFILES ===== -->

  </profiles>
</dds>
