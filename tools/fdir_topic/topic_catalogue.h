// Every topic the project's processes use, with its message type, and a type-erased reader that
// turns any of them into JSON: what fdir_topic lists, echoes and times.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fdir/transport/participant.h"

namespace fdir::tools {

struct TopicInfo {
  std::string name;       // fdir_state_3
  std::string type_name;  // fdir_msgs::VehicleState, the IDL's name of the message type
  transport::MessageType type;
};

/// The topics of a team of vehicles 0..max_vehicle: the team-wide ones, then per vehicle.
std::vector<TopicInfo> KnownTopics(int max_vehicle);
/// The entry of `name` (a per-vehicle topic of any id 0..63 is known). nullptr for an unknown name.
const TopicInfo* FindTopic(const std::vector<TopicInfo>& topics, const std::string& name);
/// "fdir_plant_truth, ..., fdir_state_<id>, ..." for error messages.
std::string KnownTopicNames();

/// A reader of one topic whatever its type: Take() returns the next sample as one JSON object
/// (char arrays as text), or an empty string when none is waiting.
class AnyReader {
 public:
  AnyReader(transport::Participant& participant, const TopicInfo& topic);
  ~AnyReader();
  std::string Take();
  /// Takes (and drops) every waiting sample; returns how many.
  long Drain();
  int MatchedWriters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdir::tools
