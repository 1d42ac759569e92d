#include "neuroshard/hw/expert_forms.hpp"

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::FloatConductance: return "float_conductance";
    case Backend::FloatCurrent: return "float_current";
    case Backend::FixedCurrent: return "fixed_current";
    case Backend::FixedConductance: return "fixed_conductance";
  }
  return "unknown";
}

const NetworkSpec& ExpertForms::spec(Backend backend) const {
  const NetworkSpec* form = nullptr;
  switch (backend) {
    case Backend::FloatConductance: form = &reference; break;
    case Backend::FloatCurrent: form = &current.spec; break;
    case Backend::FixedCurrent: form = &fixed.spec; break;
    case Backend::FixedConductance:
      if (!fixed_conductance)
        fail_parameter("expert '{}' has no fixed-point conductance model: it needs a profile with programmable neurons",
                       name);
      form = &fixed_conductance->spec;
      break;
  }
  if (!form || form->populations.empty()) fail_parameter("expert '{}' has no {} form", name, backend_name(backend));
  return *form;
}

ExpertForms expert_forms(const NamedExpert& expert, const ResourceProfile& profile, const MappingOptions& mapping,
                         const QuantiserOptions& quantiser) {
  ExpertForms forms{expert.name, expert.spec, map_to_current(expert.spec, profile, mapping), {}, std::nullopt};
  forms.fixed = quantise(forms.current.spec, profile, quantiser);
  if (profile.neurons.programmable_neurons)
    forms.fixed_conductance = quantise_conductance(forms.reference, forms.current.spec, profile, quantiser);
  return forms;
}

}  // namespace neuroshard::hw
