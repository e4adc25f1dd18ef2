#pragma once
// Numbers of the distinct designs of a run, 0, 1, ... in the order their keys are first seen:
// what tells a row's design from earlier rows' (the `source` column of evaluations.csv) in a
// run of any length. Each key is kept as its 128-bit digest (XXH3; two keys of one digest need
// about 2^64 designs) with its number, in an open-addressing table in memory: at most 1e6
// designs a study (docs/spec.md), about 34 B each, and no query per row on rank 0's path.
#include <cstdint>
#include <string_view>
#include <vector>

namespace halfcar {

class DesignNumbering {
 public:
  DesignNumbering();

  // The number of the design with this key (a new number for a key not seen before). Not
  // thread-safe.
  long NumberOf(std::string_view key);
  long size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t low = 0, high = 0;
    std::int64_t number = -1;  // -1: empty
  };
  void Grow();

  std::vector<Slot> slots_;  // a power of two, at most 70 % full
  long size_ = 0;
};

}  // namespace halfcar
