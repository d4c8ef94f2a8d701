// SPDX-License-Identifier: MIT
#include "quadcert/certify/position_saturation.h"

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "quadcert/certify/condition_inputs.h"
#include "quadcert/control/position_law.h"
#include "quadcert/control/target_angles.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

namespace {

/// The defaults of the condition's own keys (see position_saturation_defaults()).
struct PositionSaturationDefaults {
  /// The under-actuated tilt the paper says (11)-(12) avoid (remark after (12)) [deg]: the
  /// default limit and the largest allowed one (cos(limit) >= 0 is what makes a corner value
  /// v <= 0 a failure, see the file comment of the header).
  double max_tilt_deg = 90.0;
  /// §5.1's circle has |ẍ^d|, |ÿ^d| <= a·ω² = 5 m·(0.2 rad/s)² [m/s²].
  double reference_accel_xy_m_s2 = 5.0 * 0.2 * 0.2;
  /// z^d is constant in §5.1 and §5.2 [m/s²].
  double reference_accel_z_m_s2 = 0.0;
};

const char* const kAxes[] = {"x", "y", "z"};

class PositionSaturationCondition : public TemplatedCondition<PositionSaturationCondition> {
 public:
  PositionSaturationCondition()
      : axes_{PositionAxisSlots::declare(in_, kAxes[0], PositionGainInputs::kSaturation),
              PositionAxisSlots::declare(in_, kAxes[1], PositionGainInputs::kSaturation),
              PositionAxisSlots::declare(in_, kAxes[2], PositionGainInputs::kSaturation)},
        gravity_(in_.scenario_key(kGravityKey, "m/s^2")),
        limit_(in_.condition_key(kPositionSaturationMaxTiltKey, "deg")),
        accel_xy_(in_.condition_key(kPositionSaturationAccelXyKey, "m/s^2")),
        accel_z_(in_.condition_key(kPositionSaturationAccelZKey, "m/s^2")) {}
  std::string name() const override { return "position-saturation"; }
  std::string claim() const override {
    return "the arctan saturation of (9), (10) and the z law keeps, for every state and every "
           "reference acceleration within the bounds, tau3 + g bounded away from 0 (fully "
           "actuated, after (12)) and the tilt commanded by (11)-(12) (exact form) below "
           "position_saturation.max_tilt_deg";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    return {
        {"thrust_margin", "inf over states of tau3 + g [m/s^2]", true},
        {"tilt_margin", "cos(sup over states of the commanded tilt) - cos(max_tilt_deg)", true}};
  }
  void check_values(const std::vector<Interval>& v) const override {
    const InputValues<Interval> in(v);
    for (const auto& axis : axes_) {
      for (const InputSlot gain : axis.all()) {
        if (!(in[gain].lo() >= 0.0)) {
          throw InvalidInput(key(gain) + ": " + format_number(in[gain].lo()) +
                             " is not allowed for position-saturation (need >= 0)");
        }
      }
    }
    if (!in[gravity_].degenerate() || !(in[gravity_].lo() > 0.0)) {
      throw InvalidInput(key(gravity_) + ": position-saturation needs a fixed value > 0");
    }
    const PositionSaturationDefaults limits;
    if (!(in[limit_].lo() > 0.0 && in[limit_].hi() <= limits.max_tilt_deg)) {
      throw InvalidInput(key(limit_) + ": [" + format_number(in[limit_].lo()) + ", " +
                         format_number(in[limit_].hi()) + "] is outside the allowed range (0, " +
                         format_number(limits.max_tilt_deg) + "] deg");
    }
    for (const InputSlot bound : {accel_xy_, accel_z_}) {
      if (!(in[bound].lo() >= 0.0)) {
        throw InvalidInput(key(bound) + ": " + format_number(in[bound].lo()) +
                           " is outside the allowed range [0, inf) m/s^2");
      }
    }
  }

  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    using std::atan;
    using std::cos;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const InputValues<S> in(v);
    const S atan_plus = atan(S(kInf));    // encloses +π/2: the upper saturation extreme
    const S atan_minus = atan(S(-kInf));  // encloses -π/2
    const double g = fixed_input_value(in[gravity_], name(), key(gravity_));
    // The largest |τ1|, |τ2| (atan = -π/2, a = +A_xy) and the smallest τ3 (atan = +π/2,
    // a = -A_z), each from the one law (9)/(10)/z.
    const S tau1 =
        position_law_from_atans(axes_[0].read(in), atan_minus, atan_minus, in[accel_xy_]);
    const S tau2 =
        position_law_from_atans(axes_[1].read(in), atan_minus, atan_minus, in[accel_xy_]);
    const S tau3 =
        position_law_from_atans(axes_[2].read(in), atan_plus, atan_plus, S(-in[accel_z_]));
    const S thrust_margin = tau3 + g;
    // (11)-(12) at the corner (ψ^d = 0; the tilt does not depend on ψ^d).
    const TargetAttitude<S> t =
        target_attitude(tau1, tau2, tau3, S(0.0), g, TargetAngleForm::kExact);
    const S cos_tilt = cos(t.roll_rad) * cos(t.pitch_rad);
    const S deg_to_rad = 4.0 * atan(S(1.0)) / 180.0;  // π/180, enclosed on intervals
    const S cos_limit = cos(in[limit_] * deg_to_rad);
    return {thrust_margin, S(cos_tilt - cos_limit)};
  }

 private:
  const std::string& key(InputSlot slot) const { return in_.inputs()[slot.index].key; }

  InputList in_;
  std::array<PositionAxisSlots, 3> axes_;  ///< m, n of x, y, z
  InputSlot gravity_, limit_, accel_xy_, accel_z_;
};

}  // namespace

std::unique_ptr<Condition> make_position_saturation_condition() {
  return std::make_unique<PositionSaturationCondition>();
}

std::map<std::string, double> position_saturation_defaults() {
  const PositionSaturationDefaults d;
  return {{kPositionSaturationMaxTiltKey, d.max_tilt_deg},
          {kPositionSaturationAccelXyKey, d.reference_accel_xy_m_s2},
          {kPositionSaturationAccelZKey, d.reference_accel_z_m_s2}};
}

}  // namespace qc
