// Which tracker track serves a plot: the one linking rule of every input
// path (CSV, DDS, ASTERIX; offline and daemon) and of the checkpoint
// (docs/design.md "Tracks"). The readers only intern: a track under its own
// identity (its track number first, AircraftIdentity) with the address and
// Mode 3/A code the tracker gives it in TrackState; a plot under its own
// (track_id > mode_s > mode_3a, Plot::identity_kind). Here the two meet,
// and the pipeline gives a linked plot its track's identity before any stage
// sees it (Pipeline: Linked), so that a plot with only an address is, from
// kinematics to transponder delay, exactly the plot that carries the track
// number — the same estimates, bit for bit:
//
//  - a plot that carries the tracker's track number (identity_kind kTrack)
//    is served by that track: they are one interned identity;
//  - else a plot with a Mode S address is served by the track the tracker
//    associates that address with now (a track with a track number and that
//    address; a track without a number is interned under the address itself);
//  - else a plot with only a Mode 3/A code is served by the track with that
//    code, only while the identity check holds the code unambiguous among
//    the plots (the caller says so: the plot passed IdentityCheck) and no
//    two tracks claimed it within the window.
//
// Track numbers are the tracker's: a radar's own I048/161 track number is
// never an identity (the ASTERIX feed does not read it), so it never links.
//
// Re-linking: when the tracker moves an address (or code) to another track,
// the new track owns it from its first state carrying it and the old one
// loses it; a track whose address changes leaves its old one at once.
//
// Per plot: O(1), no allocation — the serving track is cached per plot
// identity and revalidated against the owner's current address (an address
// is recorded on a track exactly while that track owns it), and the hash is
// consulted only when that check fails. Tracks: the address map grows (a
// node per new address); the per-code table is fixed (4096 codes).
#pragma once

#include "ssrbias/core/types.hpp"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

class TrackLinks {
 public:
  explicit TrackLinks(double window_s) : window_s_(window_s) {}

  /// Room for aircraft indices < n.
  void Ensure(std::size_t n);

  /// A track state of track `track` (accepted by the aircraft table) with the
  /// address and code the tracker associates with it now (0 / kNoMode3A: none).
  void OnTrack(AircraftIndex track, std::uint32_t address, std::uint16_t code, TimeS t);

  /// The identity that plot (plot.aircraft ≥ 0) is processed under: the
  /// linked track, else plot.aircraft itself.
  /// code_usable: the identity check holds the plot's Mode 3/A code
  /// unambiguous (it judged the plot and passed it).
  [[nodiscard]] AircraftIndex Serving(const Plot& plot, bool code_usable);

  /// Times an address or code moved from one track to another.
  [[nodiscard]] std::int64_t relinks() const { return relinks_; }

  /// Checkpoint (own section, track_links): each track's address and code,
  /// and the code table; the address map is rebuilt from the tracks.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  struct Track {
    std::uint32_t address = 0;          ///< owned now (0: none)
    std::uint16_t code = kNoMode3A;     ///< claimed now (kNoMode3A: none)
  };
  struct Code {
    AircraftIndex owner = kNoAircraft;
    double t = kNaN;                ///< owner's last claim
    double ambiguous_until = kNaN;  ///< two tracks claimed it within the window
  };

  void ClaimAddress(AircraftIndex track, std::uint32_t address);
  void ClaimCode(AircraftIndex track, std::uint16_t code, TimeS t);
  [[nodiscard]] AircraftIndex AddressOwner(std::uint32_t address) const;

  double window_s_;
  std::vector<Track> tracks_;              ///< per aircraft index, as a track
  std::vector<AircraftIndex> cache_;       ///< per aircraft index, as a plot identity: last serving track
  std::unordered_map<std::uint32_t, AircraftIndex> by_address_;
  std::vector<Code> codes_ = std::vector<Code>(4096);
  std::int64_t relinks_ = 0;
};

}  // namespace ssrbias
