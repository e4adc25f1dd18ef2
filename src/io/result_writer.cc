#include "io/result_writer.h"

#include <iostream>

#include "io/json_reader.h"

namespace halfcar::io {

void WriteJsonResult(const nlohmann::json& result, const std::string& file) {
  const std::string text = result.dump(2) + "\n";
  if (file.empty()) {
    std::cout << text;
  } else {
    WriteFileAtomically(file, text);
  }
}

}  // namespace halfcar::io
