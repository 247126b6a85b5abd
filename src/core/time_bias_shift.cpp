// Time-stamp biases in the network filter bank (time_bias_shift.hpp).
#include "ssrbias/core/time_bias_shift.hpp"

namespace ssrbias {

TimeBiasShift::TimeBiasShift(int n_radars, double prior_sigma_s)
    : gate_var_(static_cast<std::size_t>(n_radars), prior_sigma_s * prior_sigma_s) {}

void TimeBiasShift::SetCandidates(const Eigen::Ref<const Eigen::VectorXd>& mean, const Eigen::MatrixXd& Ptt,
                                  std::vector<Candidate>* cand) {
  const auto n = static_cast<int>(Ptt.rows());
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd Prel = C * Ptt * C.transpose();
  const double common = Ptt.sum() / (static_cast<double>(n) * n);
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
