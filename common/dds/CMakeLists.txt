# vantage_dds: DDS participant/QoS setup and message <-> core conversion
