// The spec of an expert's current form -> a spec of NIR models (expert_export.hpp).
#include "neuroshard/nir/expert_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "neuroshard/hw/float_compartment.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard::nir {

namespace {

using Compartment = hw::FloatCompartment::Parameters;

// The current form's parts, each read from its spec, or a NirError naming what is not there.
struct CurrentParts {
  std::size_t inputs = 0, excitatory = 0;
  double dt_ms = 0;
  Compartment exc, inh;
  models::Dense input;
  models::OneToOne exc_to_inh{0.f};
  models::AllToAllButSelf inh_to_exc{0.f};
};

const PopulationSpec& population(const NetworkSpec& spec, const char* name) {
  if (!spec.has_population(name))
    throw NirError(fmt::format("the expert's current form has no population '{}' (expected 'input', 'exc' and 'inh')",
                               name));
  return spec.population(name);
}

const Compartment& compartment(const NetworkSpec& spec, const char* name) {
  const PopulationSpec& p = population(spec, name);
  if (!p.model.is<hw::FloatCompartment>())
    throw NirError(fmt::format("population '{}' of the expert's current form is '{}', not '{}' (hw::map_to_current's "
                               "form)",
                               name, p.model.name(), hw::FloatCompartment::name));
  return p.model.parameters<hw::FloatCompartment>();
}

template <class C>
const C& wiring(const NetworkSpec& spec, const char* source, const char* target) {
  const auto j = std::find_if(spec.projections.begin(), spec.projections.end(), [&](const ProjectionSpec& p) {
    return p.source == source && p.target == target && p.port == "a_in";
  });
  if (j == spec.projections.end())
    throw NirError(fmt::format("the expert's current form has no projection {} -> {} into 'a_in'", source, target));
  if (!j->wiring.template is<C>())
    throw NirError(fmt::format("projection {} -> {} of the expert's current form is '{}', not '{}'", source, target,
                               j->wiring.name(), C::name));
  return j->wiring.template connectivity<C>();
}

CurrentParts current_parts(const NetworkSpec& spec) {
  CurrentParts c;
  c.inputs = population(spec, "input").size;
  c.excitatory = population(spec, "exc").size;
  if (population(spec, "inh").size != c.excitatory)
    throw NirError(fmt::format("the expert's current form has {} inhibitory neurons, expected one per excitatory "
                               "neuron ({})",
                               spec.population("inh").size, c.excitatory));
  c.dt_ms = spec.partition.dt_ms;
  c.exc = compartment(spec, "exc");
  c.inh = compartment(spec, "inh");
  c.input = wiring<models::Dense>(spec, "input", "exc");
  c.exc_to_inh = wiring<models::OneToOne>(spec, "exc", "inh");
  c.inh_to_exc = wiring<models::AllToAllButSelf>(spec, "inh", "exc");
  return c;
}

// CubaLIF parameters whose Euler step at dt_ms is the compartment's (see the header), with v
// measured from the compartment's initial potential v0, since NIR starts v at 0: v_nir = v - v0
// moves v_leak, the threshold and the reset by -v0, exactly. `held_charge` lowers the reset by
// what the refractory hold would have kept from v.
models::NirCubaLif::Parameters cuba_lif(const Compartment& c, std::size_t n, double dt_ms, double held_charge,
                                        const std::string& population, std::vector<std::string>& lost) {
  if (!(c.du > 0) || !(c.dv > 0))
    throw NirError(fmt::format("population '{}': du = {} and dv = {} must be > 0 (a current or potential that never "
                               "decays has no NIR time constant)",
                               population, c.du, c.dv));
  if (c.thresholds.size() != 1 && c.thresholds.size() != n)
    throw NirError(fmt::format("population '{}': {} thresholds, expected 1 or {} (one per neuron)", population,
                               c.thresholds.size(), n));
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
// w = the exc -> inh weight to u, so the charge its hold of R steps keeps from v is about
// w (1 - du) (1 - (1 - du)^R) / du, the rest of that spike's current.
double inhibitory_held_charge(const CurrentParts& c) {
  const double keep = 1.0 - c.inh.du;
  return c.exc_to_inh.weight * keep * (1.0 - std::pow(keep, c.inh.refractory_steps)) / c.inh.du;
}

}  // namespace

NetworkSpec nir_expressible(NetworkSpec current) {
  for (const char* name : {"exc", "inh"}) {
    Compartment c = compartment(current, name);
    c.refractory_steps = c.holdoff_steps = 0;
    c.v_min = -std::numeric_limits<double>::infinity();
    c.u_init = 0;
    current.population(name).model = ModelSpec::of<hw::FloatCompartment>(c);
  }
  return current;
}

ExpertExport current_expert_spec(const NetworkSpec& current) {
  const CurrentParts c = current_parts(current);
  ExpertExport out;
  NetworkSpec& spec = out.spec;
  const std::size_t n = c.excitatory;
  spec.partition.dt_ms = c.dt_ms;
  spec.partition.schedule = Schedule::ByPopulation;
  double longest_ms = std::max({c.input.delay_ms, c.exc_to_inh.delay_ms, c.inh_to_exc.delay_ms});
  if (c.input.delays_ms.size() > 0) longest_ms = std::max(longest_ms, double(c.input.delays_ms.maxCoeff()));
  spec.partition.max_delay_ms = longest_ms + c.dt_ms;
  spec.add_population<models::SpikeListSource>("input", c.inputs);
  spec.add_population<models::NirCubaLif>("exc", n, cuba_lif(c.exc, n, c.dt_ms, 0.0, "exc", out.lost));
  spec.add_population<models::NirCubaLif>("inh", n, cuba_lif(c.inh, n, c.dt_ms, inhibitory_held_charge(c), "inh", out.lost));
  spec.add_population<models::NirReadout>("output", n);
  spec.connect("input", "exc", "u", c.input);
  spec.connect("exc", "inh", "u", c.exc_to_inh);
  spec.connect("inh", "exc", "u", c.inh_to_exc);
  spec.connect("exc", "output", "u", models::OneToOne{1.0f});
  out.lost.push_back("inhibition arrives one step later: NIR delays the edge that closes the exc -> inh -> exc cycle");
  out.lost.push_back("the conductance model behind the current form (hw/current_mapping.hpp: driving forces frozen "
                     "at v_ref, theta's adaptation, the timer)");
  return out;
}

std::vector<std::string> write_expert_nir(const NetworkSpec& current, const std::filesystem::path& file,
                                          const ExportOptions& options) {
  ExpertExport e = current_expert_spec(current);
  Graph graph = to_graph(e.spec, options);
  if (options.drop_delays) e.lost.push_back("per-synapse input delays, dropped (--drop-delays)");
  write_graph(graph, file);
  return e.lost;
}

}  // namespace neuroshard::nir
