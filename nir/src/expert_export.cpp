// hw::CurrentExpert -> a spec of NIR models (expert_export.hpp).
#include "neuroshard/nir/expert_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard::nir {

namespace {

// CubaLIF parameters whose Euler step at dt_ms is the compartment's (see the header), with v
// measured from the compartment's initial potential v0, since NIR starts v at 0: v_nir = v - v0
// moves v_leak, the threshold and the reset by -v0, exactly. `held_charge` lowers the reset by
// what the refractory hold would have kept from v.
models::NirCubaLif::Parameters cuba_lif(const hw::CurrentCompartment::Parameters& c, std::size_t n, double dt_ms,
                                        double held_charge, const std::string& population,
                                        std::vector<std::string>& lost) {
  if (!(c.du > 0) || !(c.dv > 0))
    throw NirError(fmt::format("population '{}': du = {} and dv = {} must be > 0 (a current or potential that never "
                               "decays has no NIR time constant)",
                               population, c.du, c.dv));
  const double v0 = std::max(c.v_init, c.v_min);
  models::NirCubaLif::Parameters p;
  p.tau_syn.assign(n, dt_ms / c.du);
  p.tau_mem.assign(n, dt_ms / c.dv);
  p.r.assign(n, 1.0 / c.dv);
  p.w_in.assign(n, 1.0 / c.du);
  p.v_leak.assign(n, c.bias / c.dv - v0);
  p.v_reset.assign(n, -v0 - held_charge);
  p.v_threshold.resize(n);
  for (std::size_t k = 0; k < n; ++k) p.v_threshold[k] = c.thresholds[c.thresholds.size() == 1 ? 0 : k] - v0;
  p.time_unit_ms = 1.0;
  if (c.refractory_steps > 0 && held_charge > 0)
    lost.push_back(fmt::format("{}: the refractory hold of {} steps, approximated by a reset {:.3g} mV lower (the "
                               "charge of one excitatory spike over the hold)",
                               population, c.refractory_steps, held_charge));
  else if (c.refractory_steps > 0)
    lost.push_back(fmt::format("{}: the refractory hold of {} steps (NIR has no refractory period)", population,
                               c.refractory_steps));
  if (c.holdoff_steps > 0)
    lost.push_back(fmt::format("{}: the minimum interval of {} steps between spikes", population, c.holdoff_steps));
  if (c.v_min > -1e30) lost.push_back(fmt::format("{}: the floor v_min = {} mV", population, c.v_min));
  if (c.u_init != 0) lost.push_back(fmt::format("{}: the initial current u = {} (NIR starts I at 0)", population, c.u_init));
  return p;
}

// An inhibitory neuron is driven by its excitatory partner alone: a spike of the partner adds
// w = excitatory_to_inhibitory to u, so the charge its hold of R steps keeps from v is about
// w (1 - du) (1 - (1 - du)^R) / du, the rest of that spike's current.
double inhibitory_held_charge(const hw::CurrentExpert& e) {
  const double keep = 1.0 - e.inhibitory.du;
  return e.excitatory_to_inhibitory * keep * (1.0 - std::pow(keep, e.inhibitory.refractory_steps)) / e.inhibitory.du;
}

}  // namespace

hw::CurrentExpert nir_expressible(hw::CurrentExpert expert) {
  for (auto* c : {&expert.excitatory, &expert.inhibitory}) {
    c->refractory_steps = c->holdoff_steps = 0;
    c->v_min = -std::numeric_limits<double>::infinity();
    c->u_init = 0;
  }
  return expert;
}

ExpertExport current_expert_spec(const hw::CurrentExpert& e) {
  ExpertExport out;
  NetworkSpec& spec = out.spec;
  spec.partition.dt_ms = e.dt_ms;
  spec.partition.schedule = Schedule::ByPopulation;
  const std::size_t n = e.excitatory_size();
  spec.partition.max_delay_ms = (double(e.input_delay_steps.size() ? e.input_delay_steps.maxCoeff() : 0) + 1) * e.dt_ms;
  spec.add_population<models::SpikeListSource>("input", e.inputs());
  spec.add_population<models::NirCubaLif>("exc", n, cuba_lif(e.excitatory, n, e.dt_ms, 0.0, "exc", out.lost));
  spec.add_population<models::NirCubaLif>("inh", n,
                                          cuba_lif(e.inhibitory, n, e.dt_ms, inhibitory_held_charge(e), "inh", out.lost));
  spec.add_population<models::NirReadout>("output", n);
  const Eigen::MatrixXf delays_ms = e.input_delay_steps.cast<float>() * float(e.dt_ms);
  spec.connect("input", "exc", "u", models::Dense{e.input_weights, delays_ms});
  spec.connect("exc", "inh", "u", models::OneToOne{e.excitatory_to_inhibitory});
  spec.connect("inh", "exc", "u", models::AllToAllButSelf{e.inhibitory_to_excitatory});
  spec.connect("exc", "output", "u", models::OneToOne{1.0f});
  out.lost.push_back("inhibition arrives one step later: NIR delays the edge that closes the exc -> inh -> exc cycle");
  out.lost.push_back("the conductance model behind the current form (hw/current_mapping.hpp: driving forces frozen "
                     "at v_ref, theta's adaptation, the timer)");
  return out;
}

std::vector<std::string> write_expert_nir(const hw::CurrentExpert& expert, const std::filesystem::path& file,
                                          const ExportOptions& options) {
  ExpertExport e = current_expert_spec(expert);
  Graph graph = to_graph(e.spec, options);
  if (options.drop_delays) e.lost.push_back("per-synapse input delays, dropped (--drop-delays)");
  write_graph(graph, file);
  return e.lost;
}

}  // namespace neuroshard::nir
