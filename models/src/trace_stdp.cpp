// Trace STDP's set-up, and the plastic projection it runs in compiled once with the library's
// flags (trace_stdp.hpp declares that instantiation extern).
#include "neuroshard/models/trace_stdp.hpp"

#include <cmath>

namespace neuroshard {

template class MatrixProjection<models::TraceStdp>;

}  // namespace neuroshard

namespace neuroshard::models {

TraceStdp::TraceStdp(const Parameters& p) : p_(p) {
  require_positive("tau_pre_ms", p.tau_pre_ms);
  require_positive("tau_post1_ms", p.tau_post1_ms);
  require_positive("tau_post2_ms", p.tau_post2_ms);
  require_non_negative("nu_pre", p.nu_pre);
  require_non_negative("nu_post", p.nu_post);
  if (!(p.w_min <= p.w_max)) fail_parameter("w_min must be <= w_max, got w_min = {}, w_max = {}", p.w_min, p.w_max);
}

void TraceStdp::attach(const SynapseMatrix& m, const TimeGrid& time) {
  pre_table_ = decay_table(p_.tau_pre_ms, time.dt_ms(), "tau_pre_ms");
  post1_table_ = decay_table(p_.tau_post1_ms, time.dt_ms(), "tau_post1_ms");
  const double scale = static_cast<int>(p_.pre_sign) * p_.nu_pre;
  pre_increment_table_.clear();
  for (double post1 : post1_table_) pre_increment_table_.push_back(static_cast<float>(scale * post1));
  post2_table_ = decay_table(p_.tau_post2_ms, time.dt_ms(), "tau_post2_ms");
  if (m.groups() > UINT32_MAX)
    fail_parameter("trace STDP: {} delay groups (sources x (max delay + 1)), expected at most 2^32 - 1", m.groups());
  last_arrival_.assign(m.groups(), kNeverArrived);
  column_group_.resize(m.size());  // the delay group of each synapse, in column order (on_post walks columns)
  for (Index j = 0; j < m.targets(); ++j) {
    const auto column = m.column(j);
    for (std::size_t c = 0; c < column.size(); ++c)
      column_group_[m.column_begin(j) + c] = static_cast<std::uint32_t>(m.group_of_synapse(column[c]));
  }
  last_post_.assign(m.targets(), kNever);
  w_min_ = static_cast<float>(p_.w_min);
  w_max_ = static_cast<float>(p_.w_max);
  pre_increment_.assign(m.targets(), 0.f);  // = the table's last entry, as for a target that never spiked
  recent_.clear();
  recent_.reserve(m.targets());
  batch_table_.clear();
  batch_offset_.assign(m.targets(), 0);
  batch_first_ = batch_steps_ = 0;
  is_recent_.assign(m.targets(), 0);
  post_log_.clear();
}

std::vector<double> TraceStdp::decay_table(double tau_ms, double dt_ms, const char* what) {
  if (!(tau_ms / dt_ms <= kMostStepsPerTau))
    fail_parameter("trace STDP: {} = {} ms is {} steps of {} ms, expected at most {} (its trace is tabulated "
                   "per step)", what, tau_ms, tau_ms / dt_ms, dt_ms, kMostStepsPerTau);
  std::vector<double> table;
  for (Step n = 0;; ++n) {
    const double value = std::exp(-static_cast<double>(n) * dt_ms / tau_ms);
    if (value < 1e-12) break;
    table.push_back(value);
  }
  table.push_back(0.0);  // every longer elapsed time reads this zero
  return table;
}

}  // namespace neuroshard::models
