#include "lipmwalk/params.h"

#include <cmath>
#include <cstddef>
#include <type_traits>

namespace lipmwalk {
namespace {

struct RangeChecker {
  ParamError* error;
  template <class T>
  void operator()(const char* key, const T& value, ParamRange range, const char* /*unit*/) {
    if (error->key != nullptr) return;
    const double v = static_cast<double>(value);
    if (!std::isfinite(v)) {
      *error = {key, "not a finite number"};
    } else if (v < range.min || v > range.max) {
      *error = {key, "out of range"};
    }
  }
};

// Sets each visited double of *out (a copy of `to`) between from's and to's, found at the same
// offset in the two (Params is a standard-layout aggregate).
struct Interpolator {
  const Params* out_base;
  const Params* from;
  const Params* to;
  double s;
  template <class T>
  void operator()(const char* /*key*/, T& value, ParamRange /*range*/, const char* /*unit*/) const {
    if constexpr (std::is_same_v<T, double>) {
      const std::ptrdiff_t offset =
          reinterpret_cast<const char*>(&value) - reinterpret_cast<const char*>(out_base);
      const double a =
          *reinterpret_cast<const double*>(reinterpret_cast<const char*>(from) + offset);
      const double b = *reinterpret_cast<const double*>(reinterpret_cast<const char*>(to) + offset);
      value = s >= 1.0 ? b : a + s * (b - a);
    }
  }
};

}  // namespace

void InterpolateParams(const Params& from, const Params& to, double s, Params* out) {
  *out = to;
  VisitParams(*out, Interpolator{out, &from, &to, s});
}

ParamError ValidateParams(const Params& params) {
  ParamError error;
  VisitParams(params, RangeChecker{&error});
  if (error.key != nullptr) return error;

  // relations between parameters
  const PendulumParams& pe = params.pendulum;
  if (pe.balance_pivot_x_min > pe.pivot_x_min || pe.balance_pivot_x_max < pe.pivot_x_max) {
    return {"pendulum.balance_pivot_x_min", "the correction cap must contain the planning cap"};
  }
  if (pe.pivot_y > params.stance.foot_y + 0.03) {
    return {"pendulum.pivot_y", "the pivot must lie under the foot (pivot_y <= foot_y + 0.03)"};
  }
  if (params.swing.step_height_full_speed < params.swing.step_height) {
    return {"swing.step_height_full_speed", "must not be below swing.step_height"};
  }
  return error;
}

}  // namespace lipmwalk
