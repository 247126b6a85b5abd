// Paper §7, eqs (40)–(45): per-aircraft transponder-bias EKF; see header.
#include "ssrbias/core/transponder_filter.hpp"

namespace ssrbias {

void TransponderFilter::EnsureAircraft(std::size_t n) {
  if (state_.size() < n) state_.resize(n);
}

void TransponderFilter::Update(AircraftIndex a, int pair, const PairSample& s, double b_lin) {
  State& st = state_[a];
  if (st.info == 0.0) st.info = 1.0 / prior_var_;  // prior N(0, σ_b²)
  const double det = s.R(0, 0) * s.R(1, 1) - s.R(0, 1) * s.R(1, 0);
  Mat2 W;
  W << s.R(1, 1), -s.R(0, 1), -s.R(1, 0), s.R(0, 0);
  W /= det;
  const Vec2 Wh = W * s.h;
  const double w = s.h.dot(Wh);  // hᵀ R⁻¹ h
  // (1) innovation at the filter's own delay: z was linearised at b_lin.
  const Vec2 nu = s.z - s.h * (st.b - b_lin);
  // (2) gain and update, eqs (37)–(39) for a scalar state in information form.
  st.info += w;
  st.b += Wh.dot(nu) / st.info;
  st.updates++;
  // (3) consider parameters: sensitivity of b̂ to the pair's radar biases.
  int k = 0;
  while (k < st.n_pairs && st.pair[k] != pair) ++k;
  if (k == st.n_pairs) {
    if (st.n_pairs < static_cast<int>(st.pair.size())) {
      st.pair[st.n_pairs] = pair;
      st.sens[st.n_pairs].setZero();
      ++st.n_pairs;
    } else {
      k = st.n_pairs - 1;  // more pairs than tracked: fold into the last (conservative enough)
    }
  }
  st.sens[k].noalias() += s.H.transpose() * Wh;
}

void TransponderFilter::Restart(AircraftIndex a, double b, double variance) {
  State& st = state_[a];
  st.b = b;
  st.info = 1.0 / variance;
  st.n_pairs = 0;
}

void TransponderFilter::Forget(AircraftIndex a) {
  const std::int64_t plots = state_[a].plots;
  state_[a] = State{};
  state_[a].plots = plots;
}

}  // namespace ssrbias
