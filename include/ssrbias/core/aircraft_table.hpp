// The aircraft table: what the pipeline knows of each aircraft's motion and
// height, for the pair builder's extrapolation (paper §4: the first plot of a
// pair is extrapolated to the second's time with the track's velocity) and
// for the Mode C fallback of plots without Mode C.
//
// Velocity, in order of preference:
//  - the tracker's (TrackState), if recent, advanced by the acceleration seen
//    between its last two states (turns) — a plot that carries only the
//    address (or code) of a track has taken that track's identity before it
//    gets here (track_links.hpp);
//  - else the service's own kinematics on the radar-corrected plots of every
//    radar: estimation.own_kinematics = imm (default), an interacting
//    multiple model for manoeuvring targets (manoeuvre_imm.hpp), or cv, the
//    constant-velocity Kalman filter per axis of earlier versions.
// With imm the own model runs on every plot, tracks or not, so that when the
// tracks stop it is current: from kTrackFreshS to kTrackMaxAgeS after the
// last track state the velocity passes linearly from the track's to the own
// one (no jump). Judge() says when the own model's extrapolation is not to be
// trusted (a manoeuvre starting or stopping): the pair builder then forms no
// pair and counts it (Counters::pairs_manoeuvre).
#pragma once

#include "ssrbias/core/manoeuvre_imm.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/track_links.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

class AircraftTable {
 public:
  explicit AircraftTable(const PipelineContext& ctx)
      : ctx_(ctx), links_(ctx.options.estimation.identity_window_s) {}

  /// Room for aircraft indices < n (grows by doubling; allocates only then).
  void Ensure(AircraftIndex a);
  [[nodiscard]] std::size_t size() const { return state_.size(); }

  /// Height to place a plot: its Mode C, else the aircraft's last Mode C
  /// (≤ 60 s old), else NaN (the projection's default); with the source for
  /// the corrected plot. a = kNoAircraft: the plot's own Mode C or NaN.
  [[nodiscard]] double Height(AircraftIndex a, TimeS t, double mode_c_height_m, HeightSource* source) const;
  /// The plot's own Mode C placed it (reachable): remember it for the
  /// aircraft's next plots without one.
  void RememberHeight(AircraftIndex a, TimeS t, double mode_c_height_m);

  /// A traffic plot of the aircraft was seen (it is active until retired).
  void Seen(AircraftIndex a, TimeS t);
  [[nodiscard]] bool active(AircraftIndex a) const { return state_[a].active; }
  /// The aircraft has a recent track state at t (≤ 30 s): its plot is served by a track.
  [[nodiscard]] bool TrackServes(AircraftIndex a, TimeS t) const { return TrackRecent(state_[a], t); }

  /// Latest tracker velocity. False (not used) when not finite, faster than
  /// any aircraft (1500 m/s), or older than the aircraft's last track state.
  /// An accepted state also (re)links the track's address and code.
  bool OnTrack(const TrackState& t);
  /// Which track a plot that carries only an address or a code belongs to.
  [[nodiscard]] TrackLinks& links() { return links_; }
  [[nodiscard]] const TrackLinks& links() const { return links_; }

  /// Mean velocity over an extrapolation interval = velocity at its middle
  /// t_mid, with its variance per axis. False when there is none yet.
  bool Velocity(AircraftIndex a, TimeS t_mid, Vec2* v, double* var) const;

  /// Predicted position of the aircraft at t with its covariance, from the
  /// own kinematics (imm; for a per-plot innovation check). False when there
  /// is no such estimate (cv, or fewer than 3 plots so far).
  bool Predict(AircraftIndex a, TimeS t, Vec2* pos, Mat2* cov) const;

  /// Whether the extrapolation of the aircraft from t1 to t2 (a pair's, a
  /// group member's) can be trusted.
  enum class Verdict {
    kTrusted,
    kManoeuvreOnset,  ///< the onset mode dominates: the acceleration is changing
    kManoeuvreGap,    ///< manoeuvring and the gap exceeds kManoeuvreGapS
  };
  /// Only the own model (imm) is judged; the tracker's velocity is trusted.
  [[nodiscard]] Verdict Judge(AircraftIndex a, TimeS t1, TimeS t2) const;

  /// The service's own kinematics (imm or cv), with the plot corrected by the
  /// radar's current biases; it runs on every plot, tracks or not (its
  /// velocity is used while the tracker's is not recent, its position by
  /// PredictPosition for the plot screen).
  void UpdateOwnVelocity(AircraftIndex a, const Plot& plot, const RadarBias& bias);

  /// The aircraft's predicted position at t and its covariance: what a plot
  /// is checked against before it is paired (PlotScreen). imm: Predict();
  /// cv: the cv filter's position advanced with Velocity(). False when there
  /// is no state yet or it is older than 30 s.
  bool PredictPosition(AircraftIndex a, TimeS t, Vec2* p, Mat2* P) const;
  /// Forget the kinematic position (the screen refused several plots in a
  /// row: the state, not the plots, is wrong); the next plot starts it again.
  void ForgetPosition(AircraftIndex a) {
    state_[a].kf_init = false;
    state_[a].kf_n = 0;
    state_[a].imm = ManoeuvreImm{};
  }

  /// Aircraft not seen for aircraft_timeout_s before `now`, in index order;
  /// their kinematic state is forgotten.
  template <class OnRetire>
  void Retire(TimeS now, OnRetire&& on_retire) {
    const double timeout = ctx_.options.estimation.aircraft_timeout_s;
    for (std::size_t a = 0; a < state_.size(); ++a) {
      Aircraft& ac = state_[a];
      if (!ac.active || now - ac.last_seen <= timeout) continue;
      on_retire(static_cast<AircraftIndex>(a));
      ac = Aircraft{};
    }
  }

  /// Checkpoint (state_stream.hpp): every aircraft's kinematics, height
  /// memory and activity, as they are.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);
  /// The imm states, in their own checkpoint section (aircraft_kinematics,
  /// after aircraft_table): a checkpoint without it (an older version) seeds
  /// the imm from the cv filter's state (SeedKinematicsFromCv); an older
  /// version ignores the section.
  void SaveKinematics(StateOut* out) const;
  bool LoadKinematics(StateIn* in);
  void SeedKinematicsFromCv();

 private:
  struct Aircraft {
    bool active = false;
    TimeS last_seen = 0.0;
    double last_height_m = kNaN;  ///< last Mode C height (fallback for plots without)
    TimeS last_height_t = 0.0;
    // tracker velocity
    bool has_track = false;
    TimeS track_t = 0.0;
    Vec2 track_v = Vec2::Zero();
    // acceleration from successive track velocities (turns)
    bool has_accel = false;
    Vec2 track_a = Vec2::Zero();
    double track_a_var = 0.0;
    // own velocity estimate: constant-velocity Kalman filter per axis
    bool kf_init = false;
    TimeS kf_t = 0.0;
    Vec2 kf_p = Vec2::Zero(), kf_v = Vec2::Zero();
    std::array<Mat2, 2> kf_P{Mat2::Zero(), Mat2::Zero()};  // per axis [pos, vel]
    int kf_n = 0;
    // own kinematics, imm
    ManoeuvreImm imm;
  };
  [[nodiscard]] bool OwnVelocity(const Aircraft& ac, TimeS t_mid, Vec2* v, double* var) const;
  [[nodiscard]] bool TrackRecent(const Aircraft& ac, TimeS t) const;

  const PipelineContext& ctx_;
  std::vector<Aircraft> state_;
  TrackLinks links_;
};

}  // namespace ssrbias
