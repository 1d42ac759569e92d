#pragma once
// What the rewrites of a spec into its forms (map_to_current, quantise, quantise_conductance)
// and the graph of a form share.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/models/connectivity.hpp"

namespace neuroshard::hw {

// Reports name the expert's populations in words ("exc": "excitatory", "inh": "inhibitory");
// any other population by its name.
std::string report_name(std::string_view population);

// Nothing projects into it: a source, which every form keeps as it is.
bool is_source(const NetworkSpec& spec, std::string_view population);

// A form's spec before its populations and projections: the reference's partition settings at
// the form's step, and its monitors.
NetworkSpec empty_form(const NetworkSpec& reference, double dt_ms);

// Keeps a source population as it is; refuses any other population, whose model has no twin in
// the form.
void keep_source(const NetworkSpec& reference, const PopulationSpec& population, std::string_view form,
                 NetworkSpec& out);

// A dense wiring's delays, one per synapse (its uniform delay where it has no matrix).
Eigen::MatrixXf dense_delays_ms(const models::Dense& dense);

// A delay in whole steps of dt_ms (half away from zero).
std::int32_t whole_steps(double delay_ms, double dt_ms);
IntMatrix whole_steps(const Eigen::MatrixXf& delays_ms, double dt_ms);

}  // namespace neuroshard::hw
