#include "record/excitation.h"

#include <algorithm>
#include <cmath>

#include "core/body/nao_data.h"

namespace lipmwalk::record {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The leg joints that LoLA drives (kRHipYawPitch follows kLHipYawPitch), in a fixed order.
constexpr Joint kExcited[11] = {Joint::kLHipYawPitch, Joint::kLHipRoll,    Joint::kLHipPitch,
                                Joint::kLKneePitch,   Joint::kLAnklePitch, Joint::kLAnkleRoll,
                                Joint::kRHipRoll,     Joint::kRHipPitch,   Joint::kRKneePitch,
                                Joint::kRAnklePitch,  Joint::kRAnkleRoll};

}  // namespace

LolaJointArray ExcitationTargets(const ExcitationSpec& spec, const LolaJointArray& q0, double t) {
  LolaJointArray q = q0;
  const double t_steps = t - spec.hold_s;
  const double t_chirp = t_steps - spec.steps_s;
  if (t_steps < 0.0 || t_chirp >= spec.chirp_s) return q;
  const body::RobotData& data = body::NaoData();
  constexpr int n = static_cast<int>(sizeof(kExcited) / sizeof(kExcited[0]));
  for (int i = 0; i < n; ++i) {
    const int j = Index(kExcited[i]);
    // the roll joints and the hip yaw-pitch at half the amplitude: the legs must not collide
    const bool half = kExcited[i] == Joint::kLHipYawPitch || kExcited[i] == Joint::kLHipRoll ||
                      kExcited[i] == Joint::kRHipRoll || kExcited[i] == Joint::kLAnkleRoll ||
                      kExcited[i] == Joint::kRAnkleRoll;
    const double a = (half ? 0.5 : 1.0) * spec.leg_amplitude_rad;
    double u = 0.0;
    if (t_chirp < 0.0) {
      // periods spread over the range; the golden-ratio phase keeps the joints' switching apart
      const double f = static_cast<double>((i * 7) % n) / (n - 1);
      const double period =
          spec.step_period_min_s + f * (spec.step_period_max_s - spec.step_period_min_s);
      const double phase = 2.0 * kPi * std::fmod(0.618034 * i, 1.0);
      u = std::sin(2.0 * kPi * t_steps / period + phase) >= 0.0 ? 1.0 : -1.0;
    } else {
      const double k = (spec.chirp_f1_hz - spec.chirp_f0_hz) / spec.chirp_s;
      const double phase = 2.0 * kPi * (spec.chirp_f0_hz * t_chirp + 0.5 * k * t_chirp * t_chirp);
      // alternate the sign so that the legs do not swing together
      u = (i % 2 == 0 ? 1.0 : -1.0) * spec.chirp_scale * std::sin(phase);
    }
    const body::JointData& jd = data.joints[j];
    q[j] = std::clamp(q0[j] + a * u, jd.q_min + spec.limit_margin_rad,
                      jd.q_max - spec.limit_margin_rad);
  }
  return q;
}

}  // namespace lipmwalk::record
