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
