#include "core/pendulum/sagittal_pivot.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/pendulum/lipm.h"

namespace lipmwalk::pendulum {
namespace {

// The unknowns of system (9), as columns: w = (r, x0, ẋ0, x̄̇0, s̄).
enum Column : int { kR = 0, kX0 = 1, kXd0 = 2, kXd0Next = 3, kStep = 4 };

// A 4x4 sub-system counts as singular below this pivot, relative to the largest one. At t -> t_e
// the pivot that determines r_x shrinks like k² (t_e − t) |t̄_b|; 1e-12 flags only t = t_e itself.
constexpr double kSingularThreshold = 1e-12;

struct System9 {
  Eigen::Matrix<double, 4, 5> m;  // coefficients of w
  Eigen::Vector4d b;              // right-hand side
};

// eq. (9): the four rows in the five unknowns w, with (x̄0)_x = 0
System9 BuildSystem9(const SagittalPivotInput& in) {
  constexpr double kX0Next = 0.0;  // (x̄(0))_x = 0: the CoM passes over the next pivot at t̄ = 0
  const Eigen::Matrix2d phi_t = CalcLipmTransition(in.k, in.t);
  const Eigen::Matrix2d phi_e = CalcLipmTransition(in.k, in.t_e);
  const Eigen::Matrix2d phi_b = CalcLipmTransition(in.k_next, in.t_b_next);
  System9 sys;
  // clang-format off
  sys.m << 1.0, phi_t(0, 0), phi_t(0, 1), 0.0,          0.0,   // CoM position at t
           0.0, phi_t(1, 0), phi_t(1, 1), 0.0,          0.0,   // CoM velocity at t
           0.0, phi_e(1, 0), phi_e(1, 1), -phi_b(1, 1), 0.0,   // eq. (8)
           1.0, phi_e(0, 0), phi_e(0, 1), -phi_b(0, 1), -1.0;  // eq. (7)
  sys.b << in.p_x,
           in.v_x,
           phi_b(1, 0) * kX0Next,
           in.r_next + phi_b(0, 0) * kX0Next;
  // clang-format on
  return sys;
}

// Solves the rows for the unknowns `columns`, the fifth unknown `fixed` being `value`.
bool SolveFor(const System9& sys, const std::array<int, 4>& columns, int fixed, double value,
              Eigen::Vector4d* w) {
  Eigen::Matrix4d a;
  for (int j = 0; j < 4; ++j) a.col(j) = sys.m.col(columns[j]);
  const Eigen::Vector4d rhs = sys.b - sys.m.col(fixed) * value;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(a);
  lu.setThreshold(kSingularThreshold);
  if (!lu.isInvertible()) return false;
  *w = lu.solve(rhs);
  return w->allFinite();
}

bool InputValid(const SagittalPivotInput& in) {
  const bool finite = std::isfinite(in.k) && std::isfinite(in.k_next) && std::isfinite(in.t) &&
                      std::isfinite(in.p_x) && std::isfinite(in.v_x) && std::isfinite(in.t_e) &&
                      std::isfinite(in.t_b_next) && std::isfinite(in.s_next) &&
                      std::isfinite(in.r_next);
  return finite && in.k > 0.0 && in.k_next > 0.0 && in.r_min <= in.r_max;  // false for NaN caps
}

using Unknowns = Eigen::Matrix<double, 5, 1>;  // w, indexed by Column

// Solves the rows for the four unknowns other than `fixed`, which is `value`.
bool SolveAllBut(const System9& sys, int fixed, double value, Unknowns* w) {
  std::array<int, 4> columns{};
  int n = 0;
  for (int c = 0; c < 5; ++c) {
    if (c != fixed) columns[n++] = c;
  }
  Eigen::Vector4d v;
  if (!SolveFor(sys, columns, fixed, value, &v)) return false;
  for (int j = 0; j < 4; ++j) (*w)[columns[j]] = v[j];
  (*w)[fixed] = value;
  return true;
}

SagittalPivot FromUnknowns(const Unknowns& w) {
  SagittalPivot out;
  out.status = SagittalPivotStatus::kOk;
  out.r = w[kR];
  out.x0 = w[kX0];
  out.xd0 = w[kXd0];
  out.xd0_next = w[kXd0Next];
  out.s_next = w[kStep];
  return out;
}

void SetEndVelocity(const SagittalPivotInput& in, SagittalPivot* out) {
  out->v_end = CalcLipmState(in.k, out->x0, out->xd0, in.t_e).xd;
}

// System (9) with the unknown `fixed` given as `value`; where the r it gives breaks the cap, r is
// clamped and the rows give the rest (the achieved step, or the velocity left at t_e).
SagittalPivot SolveCapped(const SagittalPivotInput& in, int fixed, double value) {
  SagittalPivot out;
  if (!InputValid(in)) return out;
  const System9 sys = BuildSystem9(in);
  Unknowns w;
  if (!SolveAllBut(sys, fixed, value, &w)) {
    out.status = SagittalPivotStatus::kSingular;
    return out;
  }
  const bool capped = w[kR] < in.r_min || w[kR] > in.r_max;
  // with r fixed, det = −cosh(k̄ t̄_b) det Φ(k, t) != 0: never singular
  if (capped && !SolveAllBut(sys, kR, std::clamp(w[kR], in.r_min, in.r_max), &w)) {
    out.status = SagittalPivotStatus::kSingular;
    return out;
  }
  out = FromUnknowns(w);
  out.capped = capped;
  SetEndVelocity(in, &out);
  return out;
}

}  // namespace

const char* StatusName(SagittalPivotStatus status) noexcept {
  switch (status) {
    case SagittalPivotStatus::kOk:
      return "ok";
    case SagittalPivotStatus::kInvalidInput:
      return "invalid input";
    case SagittalPivotStatus::kSingular:
      return "singular";
  }
  return "unknown";
}

SagittalPivot SolveSagittalPivot(const SagittalPivotInput& in) noexcept {
  // the step is given: solve for (r, x0, ẋ0, x̄̇0)
  return SolveCapped(in, kStep, in.s_next);
}

SagittalPivot SolveSagittalPivotToRest(const SagittalPivotInput& in) noexcept {
  // at rest after the change: (x̄̇0)_x = 0, solve for (r, x0, ẋ0, s̄); capped, the CoM keeps some
  // velocity at t_e
  return SolveCapped(in, kXd0Next, 0.0);
}

}  // namespace lipmwalk::pendulum
