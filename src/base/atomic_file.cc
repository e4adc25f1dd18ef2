#include "base/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/errors.h"

namespace halfcar {

void WriteFileAtomically(const std::string& file, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(file);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(file + ": cannot create directory " + target.parent_path().string());
  }
  const fs::path temp = target.string() + ".partial";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(file + ": cannot write file (" + std::strerror(errno) + ")");
    }
    errno = 0;
    out << text;
    out.flush();
    const int error = errno;
    out.close();
    // A full disk shows at the flush or the close; either way the target is left as it was.
    if (out.fail()) {
      fs::remove(temp);
      throw InputError(file + ": write failed (" + std::strerror(error ? error : errno) + ")");
    }
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp);
    throw InputError(file + ": cannot move result into place: " + ec.message());
  }
}

}  // namespace halfcar
