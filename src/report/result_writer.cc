#include "report/result_writer.h"

#include <iostream>

#include "base/atomic_file.h"

namespace halfcar {

void WriteJsonResult(const nlohmann::json& result, const std::string& file) {
  const std::string text = result.dump(2) + "\n";
  if (file.empty()) {
    std::cout << text;
  } else {
    WriteFileAtomically(file, text);
  }
}

}  // namespace halfcar
