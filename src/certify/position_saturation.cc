// SPDX-License-Identifier: MIT
#include "certify/position_saturation.h"

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "control/position_law.h"
#include "control/target_angles.h"
#include "core/error.h"
#include "core/format.h"

namespace qc {

namespace {

/// The under-actuated tilt the paper says (11)-(12) avoid (remark after (12)) [deg]: the
/// default limit and the largest allowed one (cos(limit) >= 0 is what makes a corner value
/// v <= 0 a failure, see the file comment of the header).
constexpr double kMaxTiltLimitDeg = 90.0;
/// §5.1's circle has |ẍ^d|, |ÿ^d| <= a·ω² = 5 m·(0.2 rad/s)² [m/s²].
constexpr double kPaperSimReferenceAccelXy = 5.0 * 0.2 * 0.2;

const char* const kAxes[] = {"x", "y", "z"};

/// Input order: m, n of x, y, z (0-5), gravity (6), limit (7), A_xy (8), A_z (9).
enum Input : std::size_t { kGravity = 6, kLimit = 7, kAccelXy = 8, kAccelZ = 9 };

class PositionSaturationCondition : public TemplatedCondition<PositionSaturationCondition> {
 public:
  std::string name() const override { return "position-saturation"; }
  std::string claim() const override {
    return "the arctan saturation of (9), (10) and the z law keeps, for every state and every "
           "reference acceleration within the bounds, tau3 + g bounded away from 0 (fully "
           "actuated, after (12)) and the tilt commanded by (11)-(12) (exact form) below "
           "position_saturation.max_tilt_deg";
  }
  std::vector<ConditionInput> inputs() const override {
    std::vector<ConditionInput> in;
    for (const char* a : kAxes) {
      in.push_back({std::string("position.") + a + ".m", "m/s^2"});
      in.push_back({std::string("position.") + a + ".n", "m/s^2"});
    }
    in.push_back({"vehicle.gravity_m_s2", "m/s^2"});
    in.push_back({kPositionSaturationMaxTiltKey, "deg"});
    in.push_back({kPositionSaturationAccelXyKey, "m/s^2"});
    in.push_back({kPositionSaturationAccelZKey, "m/s^2"});
    return in;
  }
  std::vector<MarginSpec> margin_specs() const override {
    return {
        {"thrust_margin", "inf over states of tau3 + g [m/s^2]", true},
        {"tilt_margin", "cos(sup over states of the commanded tilt) - cos(max_tilt_deg)", true}};
  }
  void check_values(const std::vector<Interval>& v) const override {
    const auto in = inputs();
    for (std::size_t i = 0; i < 6; ++i) {
      if (!(v[i].lo() >= 0.0)) {
        throw InvalidInput(in[i].key + ": " + format_number(v[i].lo()) +
                           " is not allowed for position-saturation (need >= 0)");
      }
    }
    if (!v[kGravity].degenerate() || !(v[kGravity].lo() > 0.0)) {
      throw InvalidInput("vehicle.gravity_m_s2: position-saturation needs a fixed value > 0");
    }
    if (!(v[kLimit].lo() > 0.0 && v[kLimit].hi() <= kMaxTiltLimitDeg)) {
      throw InvalidInput(std::string(kPositionSaturationMaxTiltKey) + ": [" +
                         format_number(v[kLimit].lo()) + ", " + format_number(v[kLimit].hi()) +
                         "] is outside the allowed range (0, 90] deg");
    }
    for (const std::size_t i : {std::size_t(kAccelXy), std::size_t(kAccelZ)}) {
      if (!(v[i].lo() >= 0.0)) {
        throw InvalidInput(in[i].key + ": " + format_number(v[i].lo()) +
                           " is outside the allowed range [0, inf) m/s^2");
      }
    }
  }

  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    using std::atan;
    using std::cos;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const S atan_plus = atan(S(kInf));    // encloses +π/2: the upper saturation extreme
    const S atan_minus = atan(S(-kInf));  // encloses -π/2
    const double g = fixed_input_value(v[kGravity], name(), "vehicle.gravity_m_s2");
    // The largest |τ1|, |τ2| (atan = -π/2, a = +A_xy) and the smallest τ3 (atan = +π/2,
    // a = -A_z), each from the one law (9)/(10)/z.
    const auto axis = [&](std::size_t i) {
      PositionAxisGainsOf<S> gains;
      gains.m = v[2 * i];
      gains.n = v[2 * i + 1];
      return gains;
    };
    const S tau1 = position_law_from_atans(axis(0), atan_minus, atan_minus, v[kAccelXy]);
    const S tau2 = position_law_from_atans(axis(1), atan_minus, atan_minus, v[kAccelXy]);
    const S tau3 = position_law_from_atans(axis(2), atan_plus, atan_plus, S(-v[kAccelZ]));
    const S thrust_margin = tau3 + g;
    // (11)-(12) at the corner (ψ^d = 0; the tilt does not depend on ψ^d).
    const TargetAttitude<S> t =
        target_attitude(tau1, tau2, tau3, S(0.0), g, TargetAngleForm::kExact);
    const S cos_tilt = cos(t.roll_rad) * cos(t.pitch_rad);
    const S deg_to_rad = 4.0 * atan(S(1.0)) / 180.0;  // π/180, enclosed on intervals
    const S cos_limit = cos(v[kLimit] * deg_to_rad);
    return {thrust_margin, S(cos_tilt - cos_limit)};
  }
};

}  // namespace

std::unique_ptr<Condition> make_position_saturation_condition() {
  return std::make_unique<PositionSaturationCondition>();
}

std::map<std::string, double> position_saturation_defaults() {
  return {{kPositionSaturationMaxTiltKey, kMaxTiltLimitDeg},
          {kPositionSaturationAccelXyKey, kPaperSimReferenceAccelXy},
          {kPositionSaturationAccelZKey, 0.0}};
}

}  // namespace qc
