#include "eval/experiment.h"

#include <algorithm>
#include <limits>

namespace lipmwalk::eval {

Round CollectRound(const std::vector<std::unique_ptr<Experiment>>& experiments) {
  Round round;
  for (const auto& e : experiments) {
    if (e->done()) continue;
    std::vector<RunSpec> runs = e->Next();
    round.owners.emplace_back(e.get(), runs.size());
    round.specs.insert(round.specs.end(), runs.begin(), runs.end());
  }
  return round;
}

void DistributeRound(const Round& round, const std::vector<RunOutcome>& outcomes) {
  std::size_t k = 0;
  for (const auto& [experiment, n] : round.owners) {
    std::vector<const RunOutcome*> mine;
    for (std::size_t i = 0; i < n; ++i, ++k) mine.push_back(&outcomes.at(k));
    experiment->Take(mine);
  }
}

std::vector<SeriesSample> Slice(const std::vector<SeriesSample>& s, double from, double to) {
  std::vector<SeriesSample> out;
  for (const SeriesSample& x : s) {
    if (x.t + 5e-7 >= from && x.t < to) out.push_back(x);
  }
  return out;
}

double AlongDirection(Direction d, const Pose2& v) {
  switch (d) {
    case Direction::kForward:
      return v.x;
    case Direction::kBackward:
      return -v.x;
    case Direction::kSideways:
      return v.y;
    case Direction::kTurning:
      return v.theta;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

RampPoint RampPointOf(Direction d, const std::vector<const RunOutcome*>& outcomes) {
  RampPoint p;
  std::vector<double> speeds, errors;
  for (const RunOutcome* o : outcomes) {
    ++p.seeds;
    if (o->result.fell) {
      ++p.falls;
      p.measured_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
      p.com_error_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    speeds.push_back(AlongDirection(d, o->result.window.gt_mean_velocity));
    errors.push_back(o->result.window.com_error_y_mm_mean);
    p.measured_per_seed.push_back(speeds.back());
    p.com_error_per_seed.push_back(errors.back());
  }
  if (!speeds.empty()) {
    p.measured_mean = Mean(speeds);
    p.measured_min = *std::min_element(speeds.begin(), speeds.end());
    p.measured_max = *std::max_element(speeds.begin(), speeds.end());
    p.com_error_y_mm = Mean(errors);
  }
  return p;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace lipmwalk::eval
