#pragma once
// Numbers as text in result files and messages: the shortest decimal that reads back to the
// same double (so CSV and JSON values round-trip exactly), "NaN" / "Inf" / "-Inf" otherwise.
#include <string>

namespace halfcar {

std::string FormatNumber(double value);

}  // namespace halfcar
