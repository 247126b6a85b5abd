// Interns aircraft identities (docs/design.md: track_id if present, else mode_s, else
// mode_3a) to dense indices so the per-plot path indexes arrays, not maps.
// Interning a new identity allocates; a known one does not.
#pragma once

#include "ssrbias/core/types.hpp"

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ssrbias {

class AircraftRegistry {
 public:
  /// Index of an identity, created on first sight. Empty → kNoAircraft.
  AircraftIndex Intern(std::string_view identity);
  /// Index of a known identity, kNoAircraft if never seen.
  [[nodiscard]] AircraftIndex Find(std::string_view identity) const;
  [[nodiscard]] const std::string& Name(AircraftIndex index) const { return names_[index]; }
  [[nodiscard]] std::size_t size() const { return names_.size(); }

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, AircraftIndex, Hash, std::equal_to<>> index_;
  std::vector<std::string> names_;
};

/// Identity of a plot from its optional columns (docs/design.md): the prefix keeps the
/// three namespaces apart ("track:1234", "mode_s:4CA2F1", "mode_3a:7421");
/// empty when all three are empty.
std::string AircraftIdentity(std::string_view track_id, std::string_view mode_s,
                             std::string_view mode_3a);

}  // namespace ssrbias
