#pragma once
// Output files appear whole or not at all: written to "<file>.partial", then renamed over
// the target, so a crash, a kill or a full disk never leaves a half-written result.
#include <cerrno>
#include <fstream>
#include <string>
#include <string_view>

namespace halfcar {

// Creates the parent directory if needed. Throws InputError naming `file` when the directory
// cannot be created or the file cannot be written (the partial file is removed).
void WriteFileAtomically(const std::string& file, const std::string& text);

// The same for a file written piece by piece (a table of many rows), so that its text never
// needs to be in memory whole. Nothing appears at `file` until Commit; destroyed without it
// (an exception on the way), the partial file is removed.
class AtomicFileWriter {
 public:
  // Creates the parent directory and opens "<file>.partial"; throws InputError as above.
  explicit AtomicFileWriter(std::string file);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Append(std::string_view text) {
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out_ && error_ == 0) error_ = errno;  // the first failure's reason, for Commit
  }
  // Flushes, closes and renames over `file`; throws InputError when a write failed (a full
  // disk shows here at the latest), leaving the target as it was. Once only.
  void Commit();

 private:
  std::string file_, temp_;
  std::ofstream out_;
  bool committed_ = false;
  int error_ = 0;
};

}  // namespace halfcar
