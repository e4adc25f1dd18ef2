#include "model/iso8608_road_class.h"

#include <cmath>

namespace halfcar {

std::optional<double> Iso8608DisplacementPsd(const std::string& road_class) {
  if (road_class.size() != 1 || road_class[0] < 'A' || road_class[0] > 'H') return std::nullopt;
  return 16e-6 * std::pow(4.0, road_class[0] - 'A');
}

std::optional<double> Iso8608Roughness(const std::string& road_class) {
  const std::optional<double> gd = Iso8608DisplacementPsd(road_class);
  if (!gd) return std::nullopt;
  return M_PI * kIso8608ReferenceFrequency * kIso8608ReferenceFrequency * *gd;
}

std::string Iso8608ClassOf(double roughness) {
  const double gd = roughness / (M_PI * kIso8608ReferenceFrequency * kIso8608ReferenceFrequency);
  // Class k spans [16e-6 4^k / 2, 16e-6 4^k * 2).
  const double k = std::floor(std::log(gd / 8e-6) / std::log(4.0));
  const int index = k < 0 ? 0 : (k > 7 ? 7 : static_cast<int>(k));
  return std::string(1, static_cast<char>('A' + index));
}

}  // namespace halfcar
