// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The scalar of a templated control equation whose gains and states may have different
/// scalar types. A certifier bisects boxes of gains (qc::Interval gains, interval or double
/// states), a gradient search differentiates with respect to gains or states (qc::AutoDiff),
/// and the simulator runs everything on `double`. The rule: the result has the one scalar
/// among the arguments that is not `double` (or `double` if all are); mixing two different
/// non-`double` scalars is a compile-time error.

#include <type_traits>

namespace qc {

namespace detail {

template <class... Ts>
struct MixedScalarImpl;

template <>
struct MixedScalarImpl<> {
  using type = double;
};

template <class T, class... Ts>
struct MixedScalarImpl<T, Ts...> {
  using rest = typename MixedScalarImpl<Ts...>::type;
  static_assert(std::is_same_v<T, double> || std::is_same_v<rest, double> ||
                    std::is_same_v<T, rest>,
                "qc::MixedScalar: two different non-double scalar types in one equation");
  using type = std::conditional_t<std::is_same_v<T, double>, rest, T>;
};

}  // namespace detail

/// The common scalar of the arguments of a control equation (see the file comment).
template <class... Ts>
using MixedScalar = typename detail::MixedScalarImpl<std::remove_cv_t<Ts>...>::type;

}  // namespace qc
