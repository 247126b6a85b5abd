#include "ssrbias/core/aircraft_registry.hpp"

namespace ssrbias {

AircraftIndex AircraftRegistry::Intern(std::string_view identity) {
  if (identity.empty()) return kNoAircraft;
  if (auto it = index_.find(identity); it != index_.end()) return it->second;
  const auto idx = static_cast<AircraftIndex>(names_.size());
  names_.emplace_back(identity);
  index_.emplace(names_.back(), idx);
  return idx;
}

AircraftIndex AircraftRegistry::Find(std::string_view identity) const {
  if (auto it = index_.find(identity); it != index_.end()) return it->second;
  return kNoAircraft;
}

std::string AircraftIdentity(std::string_view track_id, std::string_view mode_s,
                             std::string_view mode_3a) {
  std::string id;
  if (!track_id.empty()) {
    id.reserve(6 + track_id.size());
    id.append("track:").append(track_id);
  } else if (!mode_s.empty()) {
    id.append("mode_s:");
    for (char c : mode_s) id.push_back(c >= 'a' && c <= 'f' ? static_cast<char>(c - 'a' + 'A') : c);
  } else if (!mode_3a.empty()) {
    id.append("mode_3a:").append(mode_3a);
  }
  return id;
}

}  // namespace ssrbias
