// Antibody concentrations: the paper's static eqs. 1-2 and a Farmer/Ishiguro dynamic variant.
//
// Static (default):   A_i = alpha g_i + (beta / N) S_i - K_i,   S_i = sum_j m_ij g_j    (1), (2)
// Dynamic (switch):   dA_i/dt = (alpha g_i + (beta / N) S_i - K_i) a_i - lambda A_i,
//                     a_i = 1 / (1 + exp(0.5 - A_i))     (Ishiguro's squash),
// integrated with explicit Euler over the time between calls; a new antibody starts at
// initial_concentration. The a_i factor makes a grown antibody grow faster (the winner keeps
// its lead), lambda bounds A_i; in a constant scene the static and dynamic rankings agree.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

namespace immune_core {

struct ImmuneNetworkParams {
  double alpha = 1.0;
  double beta = 1.0;
  double natural_death_rate = 0.0;  ///< K_i, the same for every antibody unless given per call
  bool dynamic = false;
  double dynamic_decay_per_s = 2.0;    ///< lambda
  double dynamic_max_dt_s = 0.1;       ///< a longer gap between calls is clipped to this
  double initial_concentration = 0.0;  ///< A of an antibody seen for the first time
  double concentration_limit = 1e3;    ///< |A| is clipped to this (guards against blow-up)
};

/// Ishiguro's squashing function.
double squash(double A);

class ImmuneNetwork {
 public:
  explicit ImmuneNetwork(const ImmuneNetworkParams& params = {}) : params_(params) {}

  const ImmuneNetworkParams& params() const { return params_; }

  /// Eq. 1 for one antibody.
  double static_concentration(double g_i, double S_i, double N, double K_i) const;

  /// Concentrations of antibodies `ids` with affinities `g` and stimulation S (eq. 2, computed
  /// by the caller, e.g. IdiotypicCoupling). N = ids.size(). Static or dynamic per params;
  /// `time_s` is the current time (dynamic only). Returns A in `A_out`.
  void concentrations(const std::vector<std::int32_t>& ids, const std::vector<double>& g,
                      const std::vector<double>& S, double time_s, std::vector<double>* A_out);

  /// Index of the highest concentration (ties: the first); -1 when empty.
  static int select(const std::vector<double>& A);

  /// Forgets dynamic state.
  void reset();

  /// Dynamic state, for tests.
  const std::map<std::int32_t, double>& dynamic_state() const { return state_; }

 private:
  ImmuneNetworkParams params_;
  std::map<std::int32_t, double> state_;
  double last_time_s_ = 0.0;
  bool has_time_ = false;
};

}  // namespace immune_core
