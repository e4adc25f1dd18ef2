#include "base/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "base/errors.h"

namespace halfcar {

AtomicFileWriter::AtomicFileWriter(std::string file)
    : file_(std::move(file)), temp_(file_ + ".partial") {
  namespace fs = std::filesystem;
  const fs::path target(file_);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(file_ + ": cannot create directory " + target.parent_path().string());
  }
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(file_ + ": cannot write file (" + std::strerror(errno) + ")");
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFileWriter::Commit() {
  namespace fs = std::filesystem;
  if (committed_) throw std::logic_error("AtomicFileWriter::Commit: " + file_ + " already committed");
  committed_ = true;
  std::error_code ec;
  // A full disk shows at a write, the flush or the close; either way the target is left as
  // it was.
  if (error_ == 0) {
    errno = 0;
    out_.flush();
    if (!out_) error_ = errno;
  }
  out_.close();
  if (out_.fail()) {
    fs::remove(temp_, ec);
    throw InputError(file_ + ": write failed (" +
                     (error_ != 0 ? std::strerror(error_) : "the stream failed") + ")");
  }
  fs::rename(temp_, file_, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(temp_, ec);
    throw InputError(file_ + ": cannot move result into place: " + why);
  }
}

void WriteFileAtomically(const std::string& file, const std::string& text) {
  AtomicFileWriter writer(file);
  writer.Append(text);
  writer.Commit();
}

}  // namespace halfcar
