#include "immune_core/immune_network.hpp"

#include <algorithm>
#include <cmath>

namespace immune_core {

double squash(double A) { return 1.0 / (1.0 + std::exp(0.5 - A)); }

double ImmuneNetwork::static_concentration(double g_i, double S_i, double N, double K_i) const {
  const double coupling = N > 0 ? params_.beta / N * S_i : 0.0;
  return params_.alpha * g_i + coupling - K_i;
}

void ImmuneNetwork::concentrations(const std::vector<std::int32_t>& ids,
                                   const std::vector<double>& g, const std::vector<double>& S,
                                   double time_s, std::vector<double>* A_out) {
  const std::size_t n = ids.size();
  A_out->resize(n);
  const double N = static_cast<double>(n);
  const double K = params_.natural_death_rate;
  if (!params_.dynamic) {
    for (std::size_t i = 0; i < n; ++i) (*A_out)[i] = static_concentration(g[i], S[i], N, K);
    return;
  }
  double dt = has_time_ ? std::clamp(time_s - last_time_s_, 0.0, params_.dynamic_max_dt_s)
                        : params_.dynamic_max_dt_s;
  last_time_s_ = time_s;
  has_time_ = true;
  // Antibodies that left the repertoire (sheep penned or lost) are forgotten.
  if (state_.size() != n) {
    for (auto it = state_.begin(); it != state_.end();) {
      it = std::find(ids.begin(), ids.end(), it->first) == ids.end() ? state_.erase(it)
                                                                     : std::next(it);
    }
  }
  const double lim = params_.concentration_limit;
  for (std::size_t i = 0; i < n; ++i) {
    auto it = state_.find(ids[i]);
    if (it == state_.end()) it = state_.emplace(ids[i], params_.initial_concentration).first;
    double& A = it->second;
    const double drive = static_concentration(g[i], S[i], N, K);
    A += dt * (drive * squash(A) - params_.dynamic_decay_per_s * A);
    A = std::clamp(A, -lim, lim);
    (*A_out)[i] = A;
  }
}

int ImmuneNetwork::select(const std::vector<double>& A) {
  if (A.empty()) return -1;
  return static_cast<int>(std::max_element(A.begin(), A.end()) - A.begin());
}

void ImmuneNetwork::reset() {
  state_.clear();
  has_time_ = false;
}

}  // namespace immune_core
