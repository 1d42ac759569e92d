#pragma once
// What a connectivity description (models/connectivity.hpp, hw/fixed_synapses.hpp) is handed to
// build its projection, and the concept such a description satisfies.
#include <concepts>
#include <string_view>
#include <utility>

#include "neuroshard/core/population.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/core/time.hpp"

namespace neuroshard {

struct ProjectionSite {
  PopulationBase& source;
  PopulationBase& target;
  std::string_view port;
  const TimeGrid& time;
  RandomStream& rng;
};

// Refuses a site whose two populations differ in size, naming both, for connectivity that pairs
// source i with target i (`pattern` names it in the message).
void require_equal_sizes(std::string_view pattern, const ProjectionSite& site);

template <class Spec, class... Rule>
concept ConnectivitySpec = requires(const Spec& spec, const ProjectionSite& site, Rule&&... rule) {
  { spec.build(site, std::forward<Rule>(rule)...) };
};

}  // namespace neuroshard
