// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Named inputs of a condition (certify/condition.h). A condition declares each value it reads
/// once, in an InputList: its key, its unit and where the key is defined (a scenario key or
/// the condition's own). The declaration gives back a slot, and the margins read a value by its
/// slot through a small view of the values (InputValues) instead of by position (v[1 + 4·i]).
/// The gains of an axis are declared and unpacked in one place each (EsoGainSlots,
/// PositionAxisSlots), so every condition reading them gets the same keys, units and order.
///
/// The vector of values a condition is given is in the order of the declarations
/// (Condition::inputs()); the scenario keys are only named here: scenario/ checks at start-up
/// that each one exists (scenario/gain_region_toml.h).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"
#include "quadcert/control/eso.h"
#include "quadcert/control/position_law.h"

namespace qc {

/// The place of one input in a condition's vector of values.
struct InputSlot {
  std::size_t index = 0;
};

/// The inputs of a condition, declared once, in the order of its vectors of values.
class InputList {
 public:
  /// A number key of the scenario (`attitude.roll.beta1`), with its unit.
  InputSlot scenario_key(std::string key, std::string unit);
  /// A key of the condition itself (`theorem2_23.m1`), with its unit.
  InputSlot condition_key(std::string key, std::string unit);
  const std::vector<ConditionInput>& inputs() const { return inputs_; }

 private:
  InputSlot add(ConditionInput input);
  std::vector<ConditionInput> inputs_;
};

/// The values of one box or point (inputs() order), read by slot.
template <class S>
class InputValues {
 public:
  explicit InputValues(const std::vector<S>& values) : values_(values) {}
  const S& operator[](InputSlot slot) const { return values_[slot.index]; }

 private:
  const std::vector<S>& values_;
};

/// The scenario key of a gain of an attitude axis: "attitude.<axis>.<gain>".
std::string attitude_key(const std::string& axis, const std::string& gain);
/// The scenario key of a gain of a position axis: "position.<axis>.<gain>".
std::string position_key(const std::string& axis, const std::string& gain);
/// The scenario key of the sample period T.
inline constexpr const char* kSamplePeriodKey = "scenario.sample_period_s";
/// The scenario key of the gravitational acceleration g.
inline constexpr const char* kGravityKey = "vehicle.gravity_m_s2";

/// Which ESO gains of an axis a condition reads.
enum class EsoGainInputs {
  kBetas,  ///< β1, β2 (the quoted condition β2 > ¾·β1²)
  kAll,    ///< β1, β2, α, δ1 (the discrete error map)
};

/// The slots of the ESO gains of one attitude axis (scenario keys attitude.<axis>.beta1,
/// .beta2, .eso_alpha, .delta1).
struct EsoGainSlots {
  InputSlot beta1, beta2;
  std::optional<InputSlot> alpha, delta1;  ///< declared with EsoGainInputs::kAll
  static EsoGainSlots declare(InputList& list, const std::string& axis, EsoGainInputs which);
  /// The gains from the values; gains that are not declared keep EsoGainsOf's defaults (no
  /// condition reading only the betas uses them).
  template <class S>
  EsoGainsOf<S> read(const InputValues<S>& in) const {
    EsoGainsOf<S> g;
    g.beta1 = in[beta1];
    g.beta2 = in[beta2];
    if (alpha) g.alpha = in[*alpha];
    if (delta1) g.delta1 = in[*delta1];
    return g;
  }
};

/// Which gains of a position axis a condition reads.
enum class PositionGainInputs {
  kSaturation,  ///< m, n (the saturation bound (m + n)·π/2)
  kAll,         ///< m, n, k, l
};

/// The slots of the gains of one position axis (scenario keys position.<axis>.m, .n, .k, .l).
struct PositionAxisSlots {
  InputSlot m, n;
  std::optional<InputSlot> k, l;  ///< declared with PositionGainInputs::kAll
  static PositionAxisSlots declare(InputList& list, const std::string& axis,
                                   PositionGainInputs which);
  /// The gains from the values; gains that are not declared keep PositionAxisGainsOf's
  /// defaults (no condition reading only m, n uses them).
  template <class S>
  PositionAxisGainsOf<S> read(const InputValues<S>& in) const {
    PositionAxisGainsOf<S> g;
    g.m = in[m];
    g.n = in[n];
    if (k) g.k = in[*k];
    if (l) g.l = in[*l];
    return g;
  }
  /// The slots in declaration order (for checks that name each key).
  std::vector<InputSlot> all() const;
};

/// The unit of a scenario key as the declarations above give it (the ESO gains of every
/// attitude axis, the gains of every position axis, T, g), or "" for any other key: the label of
/// a key a condition reads without declaring its own unit (performance's box keys).
std::string declared_scenario_key_unit(const std::string& key);

}  // namespace qc
