#include "lola/request_text.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace lipmwalk::lola {
namespace {

// A finite number, or false with *error saying why not.
bool ParseNumber(const std::string& word, double* value, std::string* error) {
  char* end = nullptr;
  const double v = word.empty() ? 0.0 : std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size()) {
    *error = "not a number: '" + word + "'";
    return false;
  }
  if (!std::isfinite(v)) {
    *error = "not a finite number: '" + word + "' (NaN, infinity or beyond the range of double)";
    return false;
  }
  *value = v;
  return true;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Checks |value| <= limit; false with *error naming the value otherwise.
bool InRange(const char* verb, const char* name, double value, double limit, const char* unit,
             std::string* error) {
  if (std::abs(value) <= limit) return true;
  *error = std::string(verb) + ": " + name + " = " + Num(value) + " " + unit +
           " is out of range (|" + name + "| <= " + Num(limit) + " " + unit +
           "); the request is refused, the previous one stays";
  return false;
}

}  // namespace

ParseResult ParseRequestLine(const std::string& line, WalkRequest* request, std::string* error) {
  const std::string text = line.substr(0, line.find('#'));
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) return ParseResult::kEmpty;

  const std::string& verb = words[0];
  if (verb == "head" && words.size() == 2 && words[1] == "off") {
    request->upper_body.head = false;
    return ParseResult::kRequest;
  }
  std::string why;
  std::vector<double> args;
  for (std::size_t k = 1; k < words.size(); ++k) {
    double v;
    if (!ParseNumber(words[k], &v, &why)) {
      if (error) *error = why;
      return ParseResult::kError;
    }
    args.push_back(v);
  }
  auto wrong = [&](const char* usage) {
    if (error) *error = std::string("usage: ") + usage;
    return ParseResult::kError;
  };
  auto out_of_range = [&]() {
    if (error) *error = why;
    return ParseResult::kError;
  };
  using L = RequestTextLimits;

  WalkRequest r = *request;
  if (verb == "quit" || verb == "exit") {
    return args.empty() ? ParseResult::kQuit : wrong("quit");
  } else if (verb == "stand") {
    if (!args.empty()) return wrong("stand");
    r.mode = WalkRequest::Mode::kStand;
  } else if (verb == "speed") {
    if (args.size() != 3) return wrong("speed VX VY VTHETA  [m/s m/s rad/s]");
    if (!InRange("speed", "VX", args[0], L::kSpeedXy, "m/s", &why) ||
        !InRange("speed", "VY", args[1], L::kSpeedXy, "m/s", &why) ||
        !InRange("speed", "VTHETA", args[2], L::kSpeedTheta, "rad/s", &why)) {
      return out_of_range();
    }
    r.mode = WalkRequest::Mode::kSpeed;
    r.speed = {args[0], args[1], args[2]};
  } else if (verb == "target") {
    if (args.size() != 3 && args.size() != 4) return wrong("target X Y THETA [RATIO]  [m m rad]");
    const double ratio = args.size() == 4 ? args[3] : 1.0;
    if (!(ratio > 0.0 && ratio <= 1.0)) return wrong("target X Y THETA [RATIO], 0 < RATIO <= 1");
    if (!InRange("target", "X", args[0], L::kTargetXy, "m", &why) ||
        !InRange("target", "Y", args[1], L::kTargetXy, "m", &why) ||
        !InRange("target", "THETA", args[2], L::kTargetTheta, "rad", &why)) {
      return out_of_range();
    }
    r.mode = WalkRequest::Mode::kTarget;
    r.target = {args[0], args[1], args[2]};
    r.target_speed_ratio = ratio;
    ++r.id;
  } else if (verb == "steps") {
    if (args.empty() || args.size() % 3 != 0 || args.size() / 3 > kMaxRequestedSteps) {
      const std::string usage = "steps X Y THETA [X Y THETA]...  (1 to " +
                                std::to_string(kMaxRequestedSteps) + " steps) [m m rad]";
      return wrong(usage.c_str());
    }
    for (std::size_t k = 0; k < args.size(); k += 3) {
      if (!InRange("steps", "X", args[k], L::kStepXy, "m", &why) ||
          !InRange("steps", "Y", args[k + 1], L::kStepXy, "m", &why) ||
          !InRange("steps", "THETA", args[k + 2], L::kStepTheta, "rad", &why)) {
        return out_of_range();
      }
    }
    r.mode = WalkRequest::Mode::kSteps;
    r.num_steps = static_cast<int>(args.size() / 3);
    for (int k = 0; k < r.num_steps; ++k) {
      r.steps[k].step = {args[3 * k], args[3 * k + 1], args[3 * k + 2]};
    }
    ++r.id;
  } else if (verb == "head") {
    if (args.size() != 2) return wrong("head YAW PITCH  [rad rad], or head off");
    if (!InRange("head", "YAW", args[0], L::kHeadAngle, "rad", &why) ||
        !InRange("head", "PITCH", args[1], L::kHeadAngle, "rad", &why)) {
      return out_of_range();
    }
    r.upper_body.head = true;
    r.upper_body.head_yaw_rad = args[0];
    r.upper_body.head_pitch_rad = args[1];
  } else {
    if (error) {
      *error = "unknown command '" + verb + "' (stand, speed, target, steps, head, quit)";
    }
    return ParseResult::kError;
  }
  *request = r;
  return ParseResult::kRequest;
}

std::string FormatRequest(const WalkRequest& r) {
  switch (r.mode) {
    case WalkRequest::Mode::kStand:
      return "stand";
    case WalkRequest::Mode::kSpeed:
      return "speed " + Num(r.speed.x) + " " + Num(r.speed.y) + " " + Num(r.speed.theta);
    case WalkRequest::Mode::kTarget: {
      std::string s =
          "target " + Num(r.target.x) + " " + Num(r.target.y) + " " + Num(r.target.theta);
      if (r.target_speed_ratio != 1.0) s += " " + Num(r.target_speed_ratio);
      return s;
    }
    case WalkRequest::Mode::kSteps: {
      std::string s = "steps";
      for (int k = 0; k < r.num_steps && k < kMaxRequestedSteps; ++k) {
        const Pose2& p = r.steps[k].step;
        s += " " + Num(p.x) + " " + Num(p.y) + " " + Num(p.theta);
      }
      return s;
    }
  }
  return "?";
}

void RequestMailbox::Post(const WalkRequest& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  request_ = request;
  ++generation_;
}

bool RequestMailbox::TryFetch(WalkRequest* request, std::uint64_t* generation) const {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  *request = request_;
  *generation = generation_;
  return true;
}

}  // namespace lipmwalk::lola
