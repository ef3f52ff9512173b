// Benchmarks of the body model: forward kinematics, CoM, leg IK for both legs, CoM placement.
// Run: build/bench/body_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "core/body/com_placement.h"
#include "core/body/kinematics.h"
#include "core/body/leg_ik.h"

namespace lipmwalk::body {
namespace {

const BodyModel& Model() {
  static const BodyModel model = MakeBodyModel();
  return model;
}

Eigen::Isometry3d Pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// 64 walking configurations: a step cycle sampled at 64 phases (swing foot lifted up to 3 cm,
// moved +-4 cm, turned +-0.2 rad), torso 0.29 m above the support foot.
struct WalkSamples {
  std::array<Eigen::Isometry3d, 64> X_TL, X_TR;  // soles in T
  std::array<Eigen::Isometry3d, 64> X_FL, X_FR;  // soles in F
  std::array<Eigen::Vector3d, 64> p_FC;          // CoM targets in F
};

const WalkSamples& Samples() {
  static const WalkSamples s = [] {
    WalkSamples w;
    for (int i = 0; i < 64; ++i) {
      const double phase = 2.0 * 3.14159265358979 * i / 64.0;
      w.X_FL[i] = Pose(0.0, 0.05, 0.0, 0.0);
      w.X_FR[i] = Pose(0.04 * std::cos(phase), -0.05, 0.03 * std::max(0.0, std::sin(phase)),
                       0.2 * std::sin(phase));
      w.p_FC[i] = Eigen::Vector3d(0.01 * std::cos(phase), 0.03, 0.26);
      const Eigen::Isometry3d X_TF = Pose(-0.01, -0.03, -0.29, 0.0);
      w.X_TL[i] = X_TF * w.X_FL[i];
      w.X_TR[i] = X_TF * w.X_FR[i];
    }
    return w;
  }();
  return s;
}

JointArray ArmsDown() {
  JointArray q{};
  q[Index(Joint::kLShoulderPitch)] = 1.5;
  q[Index(Joint::kRShoulderPitch)] = 1.5;
  q[Index(Joint::kLElbowRoll)] = -0.1;
  q[Index(Joint::kRElbowRoll)] = 0.1;
  return q;
}

void BM_CalcLinkPoses(benchmark::State& state) {
  JointArray q = ArmsDown();
  LinkPoses poses;
  int i = 0;
  for (auto _ : state) {
    q[Index(Joint::kLKneePitch)] = 0.5 + 1e-3 * (i++ & 63);
    CalcLinkPoses(Model(), q, &poses);
    benchmark::DoNotOptimize(poses);
  }
}
BENCHMARK(BM_CalcLinkPoses);

void BM_CalcCenterOfMassFromJoints(benchmark::State& state) {
  JointArray q = ArmsDown();
  int i = 0;
  for (auto _ : state) {
    q[Index(Joint::kLKneePitch)] = 0.5 + 1e-3 * (i++ & 63);
    benchmark::DoNotOptimize(CalcCenterOfMass(Model(), q));
  }
}
BENCHMARK(BM_CalcCenterOfMassFromJoints);

// Leg IK for both legs (one call solves both, with the merge and the re-solve).
void BM_SolveLegIkBothLegs(benchmark::State& state) {
  const WalkSamples& s = Samples();
  JointArray q = ArmsDown();
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & 63;
    benchmark::DoNotOptimize(SolveLegIk(Model(), s.X_TL[k], s.X_TR[k], 0.5, &q));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SolveLegIkBothLegs);

// CoM placement over the step cycle's samples; `cold`: each from the zero-pose guess (no previous
// solution), else warm-started from the previous cycle's solution, as in the walk.
void RunPlaceCom(benchmark::State& state, bool cold) {
  const WalkSamples& s = Samples();
  const Eigen::Matrix3d R_FT = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).matrix();
  JointArray q = ArmsDown();
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), s.p_FC[0], R_FT);
  int i = 0, iterations = 0, calls = 0;
  for (auto _ : state) {
    const int k = i++ & 63;
    if (cold) p_FT = ColdStartTorsoPosition(Model(), s.p_FC[k], R_FT);
    const ComPlacementResult r =
        PlaceCom(Model(), s.X_FL[k], s.X_FR[k], s.p_FC[k], R_FT, 1.0, &p_FT, &q);
    iterations += r.iterations;
    ++calls;
    benchmark::DoNotOptimize(p_FT);
  }
  state.counters["iterations"] = static_cast<double>(iterations) / calls;
}
void BM_PlaceComColdStart(benchmark::State& state) { RunPlaceCom(state, true); }
BENCHMARK(BM_PlaceComColdStart);
void BM_PlaceComWarmStart(benchmark::State& state) { RunPlaceCom(state, false); }
BENCHMARK(BM_PlaceComWarmStart);

}  // namespace
}  // namespace lipmwalk::body
