#pragma once
// Output files appear whole or not at all: written to "<file>.partial", then renamed over
// the target, so a crash, a kill or a full disk never leaves a half-written result.
#include <string>

namespace halfcar {

// Creates the parent directory if needed. Throws InputError naming `file` when the directory
// cannot be created or the file cannot be written (the partial file is removed).
void WriteFileAtomically(const std::string& file, const std::string& text);

}  // namespace halfcar
