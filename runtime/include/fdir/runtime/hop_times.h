// Per-hop latency records for the benchmarks (bench/step_bench): with FDIR_HOP_TIMES=DIR in the
// environment, the plant and every agent note when they wrote and when their main thread took
// each sample of the three lockstep hops (measurement, neighbour state, command), on the host's
// steady clock (CLOCK_MONOTONIC: one clock for every process of the machine), and write them to
// DIR/hops_<process>.csv when the run ends. The benchmark joins the writer's and the taker's
// records of each (step, vehicle) into one-way latencies: from the write to the moment the
// process that needs the sample has it in hand (receive thread, listener and wake-up included).
// Off (the default), a record is one branch. Nothing here changes a message or a result.
// The agents also take their FDI calls' own CPU time (the thread clock, a system call) only when
// this is on: the figure is the benchmark's, and off it costs nothing per step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fdir::runtime {

class HopTimes {
 public:
  enum Kind : char {
    kMeasurementWritten = 'M',  // plant: Measurement(step) of `vehicle` written
    kMeasurementTaken = 'm',    // agent `vehicle`: its Measurement(step) taken
    kStateWritten = 'S',        // agent `vehicle`: its state of step written
    kStateTaken = 's',          // agent `vehicle`: the state of step of `peer` taken
    kCommandWritten = 'C',      // agent `vehicle`: Command(step) written
    kCommandTaken = 'c',        // plant: Command(step) of `vehicle` taken
  };

  HopTimes() = default;  // off
  /// Reads FDIR_HOP_TIMES; `process` names the file (hops_<process>.csv: letters, digits, '_').
  /// expected_records reserves room so that recording does not allocate on the way.
  HopTimes(const std::string& process, std::size_t expected_records);
  bool on() const { return !path_.empty(); }
  /// Notes the time now for (kind, step, vehicle, peer); nothing when off.
  void Note(Kind kind, int64_t step, int vehicle, int peer = -1) {
    if (on()) Add(kind, step, vehicle, peer);
  }
  /// Writes the file (once; the records are kept). False (and the reason in *error) when it cannot.
  bool Write(std::string* error);

 private:
  struct Record {
    int64_t t_ns;
    int64_t step;
    int32_t vehicle, peer;
    char kind;
  };
  void Add(Kind kind, int64_t step, int vehicle, int peer);
  std::string path_;
  std::vector<Record> records_;
};

}  // namespace fdir::runtime
