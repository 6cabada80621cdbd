#include "fdir/runtime/hop_times.h"

#include <chrono>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace fdir::runtime {

HopTimes::HopTimes(const std::string& process, std::size_t expected_records) {
  const char* dir = std::getenv("FDIR_HOP_TIMES");
  if (dir == nullptr || *dir == '\0') return;
  for (char c : process)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      throw std::invalid_argument("HopTimes: process name '" + process + "' may hold only letters, digits and '_'");
  path_ = std::string(dir) + "/hops_" + process + ".csv";
  records_.reserve(expected_records);
}

void HopTimes::Add(Kind kind, int64_t step, int vehicle, int peer) {
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch()).count();
  records_.push_back({now, step, vehicle, peer, kind});
}

bool HopTimes::Write(std::string* error) {
  if (!on()) return true;
  std::FILE* f = std::fopen(path_.c_str(), "w");
  if (f == nullptr) {
    *error = "cannot write " + path_ + " (FDIR_HOP_TIMES: does the folder exist?)";
    return false;
  }
  std::fputs("kind,step,vehicle,peer,t_ns\n", f);
  for (const Record& r : records_)
    std::fprintf(f, "%c,%lld,%d,%d,%lld\n", r.kind, static_cast<long long>(r.step), r.vehicle, r.peer,
                 static_cast<long long>(r.t_ns));
  const bool ok = std::fclose(f) == 0;
  if (!ok) *error = "cannot write " + path_;
  return ok;
}

}  // namespace fdir::runtime
