// SPDX-License-Identifier: MIT
#include "quadcert/certify/condition_inputs.h"

#include <utility>

namespace qc {

InputSlot InputList::add(ConditionInput input) {
  inputs_.push_back(std::move(input));
  return InputSlot{inputs_.size() - 1};
}

InputSlot InputList::scenario_key(std::string key, std::string unit) {
  return add({std::move(key), std::move(unit), InputSource::kScenario});
}

InputSlot InputList::condition_key(std::string key, std::string unit) {
  return add({std::move(key), std::move(unit), InputSource::kCondition});
}

std::string attitude_key(const std::string& axis, const std::string& gain) {
  return "attitude." + axis + "." + gain;
}

std::string position_key(const std::string& axis, const std::string& gain) {
  return "position." + axis + "." + gain;
}

EsoGainSlots EsoGainSlots::declare(InputList& list, const std::string& axis, EsoGainInputs which) {
  EsoGainSlots s;
  s.beta1 = list.scenario_key(attitude_key(axis, "beta1"), "1/s");
  s.beta2 = list.scenario_key(attitude_key(axis, "beta2"), "rad^0.5/s^2.5");
  if (which == EsoGainInputs::kAll) {
    s.alpha = list.scenario_key(attitude_key(axis, "eso_alpha"), "-");
    s.delta1 = list.scenario_key(attitude_key(axis, "delta1"), "rad/s");
  }
  return s;
}

PositionAxisSlots PositionAxisSlots::declare(InputList& list, const std::string& axis,
                                             PositionGainInputs which) {
  PositionAxisSlots s;
  s.m = list.scenario_key(position_key(axis, "m"), "m/s^2");
  s.n = list.scenario_key(position_key(axis, "n"), "m/s^2");
  if (which == PositionGainInputs::kAll) {
    s.k = list.scenario_key(position_key(axis, "k"), "1/m");
    s.l = list.scenario_key(position_key(axis, "l"), "s/m");
  }
  return s;
}

std::vector<InputSlot> PositionAxisSlots::all() const {
  std::vector<InputSlot> out{m, n};
  if (k) out.push_back(*k);
  if (l) out.push_back(*l);
  return out;
}

std::string declared_scenario_key_unit(const std::string& key) {
  InputList list;
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    EsoGainSlots::declare(list, axis, EsoGainInputs::kAll);
  }
  for (const char* axis : {"x", "y", "z"}) {
    PositionAxisSlots::declare(list, axis, PositionGainInputs::kAll);
  }
  list.scenario_key(kSamplePeriodKey, "s");
  list.scenario_key(kGravityKey, "m/s^2");
  for (const auto& in : list.inputs()) {
    if (in.key == key) return in.unit;
  }
  return "";
}

}  // namespace qc
