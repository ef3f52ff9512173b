#include "exec/progress.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "eval/run_pool.h"

namespace lipmwalk::exec {
namespace {

constexpr double kTtyInterval_s = 0.2;   // a terminal's line: at most 5 redraws per second
constexpr double kLogInterval_s = 30.0;  // a log's line: at least every 30 s while runs finish

std::string Printf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

double RunRate(const ProgressState& s) {
  const double ran = static_cast<double>(s.done - s.skipped);
  if (!(ran > 0.0) || !(s.elapsed_s > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return ran / s.elapsed_s;
}

double EtaSeconds(const ProgressState& s) {
  if (s.done >= s.total) return 0.0;
  const double rate = RunRate(s);
  if (std::isnan(rate)) return rate;
  return static_cast<double>(s.total - s.done) / rate;
}

std::string FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || std::isinf(seconds)) return "?";
  const long long s = std::llround(seconds);
  char buf[48];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

std::string FormatProgressLine(const std::string& label, const ProgressState& s) {
  std::string line = label + ": " + std::to_string(s.done) + " / " + std::to_string(s.total) +
                     (s.total_open ? "+" : "") + " runs";
  if (s.total > 0) {
    // floor: 100 % only when all are done
    const long long pct = static_cast<long long>(100 * s.done / s.total);
    line += " (" + std::to_string(pct) + " %)";
  }
  if (!std::isnan(s.best)) line += ", best " + Printf("%.4f", s.best);
  const double rate = RunRate(s);
  if (!std::isnan(rate)) line += ", " + Printf(rate >= 10.0 ? "%.0f" : "%.2g", rate) + " runs/s";
  if (s.done < s.total) line += ", ETA " + FormatDuration(EtaSeconds(s));
  if (s.skipped > 0) line += ", " + std::to_string(s.skipped) + " found done";
  return line;
}

ProgressLine::ProgressLine(std::ostream& out, bool tty, std::string label, Clock clock)
    : out_(out),
      tty_(tty),
      label_(std::move(label)),
      clock_(std::move(clock)),
      start_s_(clock_()) {}

ProgressState ProgressLine::StateLocked() const {
  ProgressState s = state_;
  s.elapsed_s = clock_() - start_s_;
  return s;
}

ProgressState ProgressLine::State() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return StateLocked();
}

void ProgressLine::AddTotal(std::int64_t n, bool open) {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_.total += n;
  state_.total_open = open;
  MaybeWriteLocked(false);
}

void ProgressLine::SetTotal(std::int64_t n, bool open) {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_.total = n;
  state_.total_open = open;
  MaybeWriteLocked(false);
}

void ProgressLine::AddDone(std::int64_t n, bool ran) {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_.done += n;
  if (!ran) state_.skipped += n;
  MaybeWriteLocked(false);
}

void ProgressLine::SetBest(double best) {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_.best = best;
  MaybeWriteLocked(false);
}

void ProgressLine::CloseTotal() {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_.total_open = false;
}

void ProgressLine::Log(const std::string& message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (tty_ && drawn_) out_ << "\r\x1b[K";
  out_ << message << "\n";
  if (tty_ && drawn_) {
    drawn_ = false;
    WriteLocked();
  }
  out_.flush();
}

void ProgressLine::Finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  state_.total_open = false;
  // a log's last line only if it would say something new
  if (tty_ || state_.done != last_done_ || state_.total != last_total_ ||
      !(state_.best == last_best_ || (std::isnan(state_.best) && std::isnan(last_best_)))) {
    WriteLocked();
  }
  if (tty_) out_ << "\n";
  out_.flush();
  drawn_ = false;
  finished_ = true;
}

void ProgressLine::MaybeWriteLocked(bool force) {
  if (finished_) return;
  const double now = clock_();
  if (tty_) {
    if (force || last_write_s_ < 0.0 || now - last_write_s_ >= kTtyInterval_s) WriteLocked();
    return;
  }
  if (state_.done == last_done_ && !force) return;  // nothing new to say
  const std::int64_t decile = state_.total > 0 ? 10 * state_.done / state_.total : 0;
  if (force || decile > last_decile_ || now - last_write_s_ >= kLogInterval_s) WriteLocked();
}

void ProgressLine::WriteLocked() {
  const ProgressState s = StateLocked();
  const std::string line = FormatProgressLine(label_, s);
  if (tty_) {
    out_ << "\r" << line << "\x1b[K";
    drawn_ = true;
  } else {
    out_ << line << "\n";
  }
  out_.flush();
  last_write_s_ = clock_();
  last_decile_ = s.total > 0 ? 10 * s.done / s.total : 0;
  last_done_ = s.done;
  last_total_ = s.total;
  last_best_ = s.best;
}

void InstallProgress(ProgressLine* line, bool batches_add_total) {
  if (line == nullptr) {
    eval::SetRunObserver({});
    return;
  }
  eval::RunObserver o;
  if (batches_add_total) o.planned = [line](int n) { line->AddTotal(n, true); };
  o.done = [line](int n, bool ran) { line->AddDone(n, ran); };
  eval::SetRunObserver(std::move(o));
}

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace lipmwalk::exec
