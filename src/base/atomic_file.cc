#include "base/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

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
  errno = 0;
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFileWriter::Commit() {
  namespace fs = std::filesystem;
  out_.flush();
  const int error = errno;
  out_.close();
  // A full disk shows at a write, the flush or the close; either way the target is left as
  // it was.
  if (out_.fail()) {
    fs::remove(temp_);
    committed_ = true;
    throw InputError(file_ + ": write failed (" + std::strerror(error ? error : errno) + ")");
  }
  std::error_code ec;
  fs::rename(temp_, file_, ec);
  committed_ = true;
  if (ec) {
    fs::remove(temp_);
    throw InputError(file_ + ": cannot move result into place: " + ec.message());
  }
}

void WriteFileAtomically(const std::string& file, const std::string& text) {
  AtomicFileWriter writer(file);
  writer.Append(text);
  writer.Commit();
}

}  // namespace halfcar
