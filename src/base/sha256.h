#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lower-case hex: the checksum a design records of
// the fit result its spring came from, which `sha256sum FILE` reproduces.
#include <string>
#include <string_view>

namespace halfcar {

std::string Sha256Hex(std::string_view bytes);

}  // namespace halfcar
