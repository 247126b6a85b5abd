// Time-stamp biases in the network filter bank (time_bias_shift.hpp).
#include "ssrbias/core/time_bias_shift.hpp"

namespace ssrbias {

TimeBiasShift::TimeBiasShift(int n_radars, double prior_sigma_s)
    : gate_var_(static_cast<std::size_t>(n_radars), prior_sigma_s * prior_sigma_s) {}

void TimeBiasShift::SetCandidates(const Eigen::Ref<const Eigen::VectorXd>& mean, const Eigen::MatrixXd& Ptt,
                                  const std::vector<char>& estimated, std::vector<Candidate>* cand) {
  const auto n = static_cast<int>(Ptt.rows());
  // s: the radars of the network mean (indicator), m of them; a = s/m.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  for (int r = 0; r < n; ++r) s[r] = estimated[r] ? 1.0 : 0.0;
  if (s.sum() == 0.0) s.setOnes();
  const double m = s.sum();
  // Rows e_r − a: Δt_r minus the network mean (every radar: I − 11ᵀ/n).
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n) - Eigen::VectorXd::Ones(n) * (s.transpose() / m);
  const Eigen::MatrixXd Prel = C * Ptt * C.transpose();
  const double common = (s.asDiagonal() * Ptt * s.asDiagonal()).sum() / (m * m);
  for (int r = 0; r < n; ++r) {
    Candidate& c = (*cand)[r];
    c.has_time = true;
    c.time_bias_s = mean[r];
    c.time_var = Ptt(r, r);
    c.time_rel_var = Prel(r, r);
    c.time_common_var = common;
    gate_var_[r] = c.time_rel_var;
  }
}

}  // namespace ssrbias
