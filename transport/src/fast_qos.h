// The project's fixed QoS and network setup, expressed for Fast DDS 2.9.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "fdir/transport/participant.h"

namespace fdir::transport::internal {

// UDPv4 only (no shared memory), bound to network.interface_address, unicast
// discovery to network.peers (IPv4 literals or host names).
// @throws std::invalid_argument on a bad address.
// `base`: the factory's default participant QoS (the user's XML default profile, if any); the built-in
// network and security settings go over it.
eprosima::fastdds::dds::DomainParticipantQos MakeFastParticipantQos(const eprosima::fastdds::dds::DomainParticipantQos& base,
                                                                    const NetworkOptions& network, const SecurityOptions& security);

// Reliable, keep-all, volatile, no data sharing (it would leave /dev/shm files).
eprosima::fastdds::dds::DataWriterQos MakeFastWriterQos(int32_t depth);
eprosima::fastdds::dds::DataReaderQos MakeFastReaderQos(int32_t depth);

}  // namespace fdir::transport::internal
