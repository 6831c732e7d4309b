<?xml version="1.0" encoding="UTF-8"?>
<!--
  Vantage DDS profiles: LOCALHOST ONLY (the default).

  This file is the single source of truth for the built-in default: it is embedded into
  vantage_dds at build time, so every Vantage process uses exactly these settings when no
  profile file is given (BusOptions::profile_file empty and VANTAGE_DDS_PROFILE unset),
  from any working directory.

  Nothing leaves the machine: the only transport is UDPv4 bound to 127.0.0.1
  (interfaceWhiteList), the built-in transports (default UDPv4 on every interface, SHM)
  are disabled, and discovery is unicast to 127.0.0.1 only (no multicast locators at all:
  giving metatraffic unicast locators leaves the multicast list empty). Participants find
  each other through the initial peer 127.0.0.1, on the ports of participant ids
  0 .. maxInitialPeersRange-1 of the domain, so up to 32 processes per domain.

  Profile names (the contract with common/dds/src/bus.cpp; every Vantage profile file
  must define all of them):
    participant:   vantage.participant
    per topic T:   vantage.T.writer  (data_writer)
                   vantage.T.reader  (data_reader)
    with T in robot_description, observations, plan, targets, clock, truth, done.

  The participant lease (1 s, announced every 0.25 s) makes a dead process noticed in about
  1 s; the Bus enforces these two values on every participant whatever the profile says.
  Writers heartbeat every 10 ms while a sample is unacknowledged and readers answer at once,
  so a lost packet is repaired within about 10 ms (details with the topic profiles).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vantage_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="vantage.participant">
      <rtps>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>vantage_udpv4_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- ===== BEGIN TOPIC PROFILES: identical in every Vantage profile file ===== -->
    <!-- Every endpoint is reliable; max_samples / max_instances 0 = unlimited (the Fast DDS
         default of 10 instances would cap the number of robots and targets).

         Reliability timing (every writer and reader alike), tuned for lossy links: lockstep
         waits for every sample, so a lost packet stalls the whole mission until it is
         repaired. A repair is: the writer's next heartbeat, the reader's NACK, the writer's
         resend; a writer heartbeats only while some reader has not acknowledged a sample.
           writer heartbeatPeriod         10 ms (Fast DDS default 3 s; was 2 ms, 50 ms before)
           writer nackResponseDelay        0    (default 5 ms)
           writer nackSupressionDuration   0    (the default)
           reader heartbeatResponseDelay   0    (default 5 ms)
           reader initialAcknackDelay      5 ms (default 70 ms; repeated until the writer's
                                                first heartbeat: a faster late-joiner start)
         So a lost sample is repaired in about 10 ms instead of 60 ms.
         Why not faster: with 2 ms heartbeats a process that lost the CPU for a while (two
         busy cores) came back to a socket full of heartbeats, answered each, and the
         resends and repairs that followed overflowed the 208 KiB socket buffers; the drops
         fed more repairs and a lockstep run slowed from 200 steps a second to 10 and kept
         slowing (a 3000-step run took 15 to 220 s, with 50 000 to 450 000 datagrams
         dropped; the CI's timed out). At 10 ms: 7 to 13 s and none dropped, in 8 of 8
         runs (5 ms: one in four slowed; a 1 ms heartbeat response delay or a 10 ms NACK
         suppression did not help). Measured with deploy/lossy-netns.sh and
         bench/loss_runs.sh (default scenario, lockstep, 80 steps, 2 cores), at 20 % UDP
         loss the steps after step 0 take about 2.8 s (0.9 s at 2 ms, 1.6 s at 5 ms, 16 s
         with the old 50 ms), the record is identical.
         Not set: initialHeartbeatDelay (Fast DDS 2.9 parses it but never uses it).
         Not tunable here: discovery of the endpoints (SEDP) runs on Fast DDS 2.9's
         compiled-in 1 s heartbeat, so under loss most of a run's extra time is discovery.
         Static endpoint discovery (VANTAGE_DDS_DISCOVERY=static, set by the Bus, not in
         this file) avoids SEDP altogether: docs/protocol.md, "Endpoint discovery". -->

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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- observations: agent -> planner, world, agents: one sample per robot per step; nothing may be lost.
         Transient-local like every topic: a sample written before a reader has matched (a
         process that starts late, discovery still running) still reaches it, so lockstep never
         waits on a lost first sample. Keep-last 256 per robot: memory does not grow with the
         mission. A planner restarted mid-run needs only the samples since the agents' newest
         fused state, which it starts from (docs/protocol.md, "Planner failover"): a step or
         two in lockstep, a few seconds' worth in real time; 256 steps also cover a reader that
         lags that far behind (25 s at a step of 0.1 s). A reliable keep-last writer drops its
         oldest sample for each new one and never blocks. Writer payloads are allocated at
         their size (DYNAMIC_REUSABLE): the generated type's maximum (its unbounded sequence
         sized for 100 bearings) is ~12 KB per sample, the real samples ~100 bytes. The readers
         take every sample as it arrives; a late reader receives the history at once. -->
    <data_writer profile_name="vantage.observations.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="vantage.observations.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples><max_instances>0</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
    <!-- Coordinated mode's proposals (docs/protocol.md, "Coordinated"): agent -> agent, one topic per recipient (the negotiation handed to it); as the plans. -->
    <data_writer profile_name="vantage.proposal.writer">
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="vantage.proposal.reader">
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- targets: planner (or agents) -> world, agents: the fused state per source and step, also for late
         joiners. Keep last 64, not 1: in real time the world records line k only once targets(k) or a later
         one has arrived, in order, so a targets(k) lost on the wire must still be repairable after
         targets(k+1) is written (docs/protocol.md, real time). -->
    <data_writer profile_name="vantage.targets.writer">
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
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
      <!-- Reliability timing: see the comment above the first topic profile. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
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
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- ===== END TOPIC PROFILES ===== -->

  </profiles>
</dds>
