// A reader the role driver can wait on without taking from: Await() blocks up to a slice for a
// sample and keeps it; the role's next Take() (non-blocking) gets the kept one first.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "transport/participant.h"
#include "transport/reader.h"

namespace ipas::runtime {

template <class T>
class HeldReader {
 public:
  HeldReader(const transport::Participant& part, const std::string& topic, const std::string& profile)
      : reader_(part, topic, profile) {}
  std::optional<T> Take() {
    std::optional<T> s = std::move(held_);
    held_.reset();
    if (!s) s = reader_.Take(std::chrono::milliseconds(0));
    return s;
  }
  bool Await(std::chrono::milliseconds slice) {
    if (!held_) held_ = reader_.Take(slice);
    return held_.has_value();
  }
  std::size_t queued() const { return reader_.queued() + (held_ ? 1 : 0); }
  int alive_writers() const { return reader_.alive_writers(); }
  transport::Reader<T>& reader() { return reader_; }

 private:
  transport::Reader<T> reader_;
  std::optional<T> held_;
};

}  // namespace ipas::runtime
