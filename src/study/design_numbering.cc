#include "study/design_numbering.h"

// xxHash compiled into this file (no library to link or load): only its 128-bit XXH3.
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace halfcar {

DesignNumbering::DesignNumbering() : slots_(1024) {}

void DesignNumbering::Grow() {
  std::vector<Slot> old(slots_.size() * 2);
  old.swap(slots_);
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.number < 0) continue;
    std::size_t i = static_cast<std::size_t>(s.low) & mask;
    while (slots_[i].number >= 0) i = (i + 1) & mask;
    slots_[i] = s;
  }
}

long DesignNumbering::NumberOf(std::string_view key) {
  const XXH128_hash_t h = XXH3_128bits(key.data(), key.size());
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = static_cast<std::size_t>(h.low64) & mask;
  for (;; i = (i + 1) & mask) {
    const Slot& s = slots_[i];
    if (s.number < 0) break;
    if (s.low == h.low64 && s.high == h.high64) return static_cast<long>(s.number);
  }
  slots_[i] = {h.low64, h.high64, size_};
  if (10 * (size_ + 1) > 7 * static_cast<long>(slots_.size())) Grow();
  return size_++;
}

}  // namespace halfcar
