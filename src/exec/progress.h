// The progress line of the tools that run many simulations (lipmwalk-eval, lipmwalk-tune),
// whatever the executor:
//
//   lipmwalk-tune: 120 / 480 runs (25 %), best 3.4120, 2.0 runs/s, ETA 3 min 00 s
//   lipmwalk-eval: 96 / 110+ runs (87 %), 1.6 runs/s, ETA 9 s
//
// done / total runs; "+" after the total where more runs may still come (the evaluation hands its
// runs over in rounds: its total is the runs known so far, and so its ETA is that of those runs
// only, a lower bound); the tuner's best rating so far; the rate and the ETA:
//
//   rate = (done - skipped) / elapsed,   ETA = (total - done) / rate
//
// with skipped the runs counted as done without running here (results found in the jobs folder,
// generations replayed from a study's journal), so that a resumed study's ETA is not flattered by
// what it did not run. No ETA before a run has finished.
//
// On a terminal (tty) the line is rewritten in place ("\r", then the line, then "\x1b[K" to clear
// what a longer line left), at most every 0.2 s. Otherwise (a log file, a pipe) it is a plain line,
// written when the done share passes the next 10 % of the total, or 30 s after the last line when
// something changed; Finish() writes the last one. Log() prints a message line between them (on a
// terminal it clears the line, prints the message and redraws the line below it).
// Thread-safe: the runs of a population report from several threads.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <ostream>
#include <string>

namespace lipmwalk::exec {

struct ProgressState {
  std::int64_t done = 0;     ///< runs finished, including the skipped ones
  std::int64_t skipped = 0;  ///< of done: not run here (found finished, replayed)
  std::int64_t total = 0;    ///< runs known
  bool total_open = false;   ///< more runs may come than `total` ("+")
  double best = std::numeric_limits<double>::quiet_NaN();  ///< the tuner's best; NaN: none
  double elapsed_s = 0.0;                                  ///< since the start [s]
};

/// Runs per second that ran here, (done - skipped) / elapsed; NaN before any ran or time passed.
double RunRate(const ProgressState& s);
/// (total - done) / RunRate [s]; 0 when everything is done, NaN when there is no rate yet.
double EtaSeconds(const ProgressState& s);
/// "42 s", "3 min 05 s", "2 h 07 min"; "?" for NaN or a negative duration.
std::string FormatDuration(double seconds);
/// The line's text, without "\r" or "\n" (see the file comment).
std::string FormatProgressLine(const std::string& label, const ProgressState& s);

class ProgressLine {
 public:
  /// A monotonic clock [s]; the tools use std::chrono::steady_clock, the tests a fake one.
  using Clock = std::function<double()>;

  /// Writes to `out` (kept by reference); `tty`: rewrite the line in place (the tools pass
  /// isatty(stderr)); the clock's value now is the start. `label` opens the line.
  ProgressLine(std::ostream& out, bool tty, std::string label, Clock clock);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Runs more to come, and whether still more may come after them (the evaluation's rounds).
  void AddTotal(std::int64_t n, bool open);
  /// The total when it is known in advance (the tuner: particles x iterations x scenarios).
  void SetTotal(std::int64_t n, bool open);
  /// n runs finished; ran = false: counted as done without running here (see the file comment).
  void AddDone(std::int64_t n, bool ran);
  void SetBest(double best);
  /// No more runs will come: the total is what is known ("+" goes).
  void CloseTotal();
  /// Prints `message` as a line of its own (no "\n" needed), keeping the progress line intact.
  void Log(const std::string& message);
  /// Writes the final line (on a terminal: ends it with "\n"; in a log only if it says something
  /// the last line did not). Idempotent.
  void Finish();

  ProgressState State() const;

 private:
  ProgressState StateLocked() const;
  void MaybeWriteLocked(bool force);
  void WriteLocked();

  std::ostream& out_;
  const bool tty_;
  const std::string label_;
  const Clock clock_;
  const double start_s_;
  mutable std::mutex mutex_;
  ProgressState state_;
  double last_write_s_ = -1.0;     // clock time of the last line; -1: none yet
  std::int64_t last_decile_ = -1;  // non-tty: the 10 % step of the last line
  std::int64_t last_done_ = -1;    // done at the last line (nothing changed: no line)
  std::int64_t last_total_ = -1;   // total and best at the last line (Finish)
  double last_best_ = std::numeric_limits<double>::quiet_NaN();
  bool drawn_ = false;  // tty: a line is on the screen, not ended
  bool finished_ = false;
};

/// Installs `line` as the observer of every simulated run of this process (eval::RunAll, the
/// executors, the tuner; eval::SetRunObserver): a batch handed over adds to its total when
/// `batches_add_total` (the evaluation, whose total grows by rounds), each finished run to done.
/// nullptr removes it. The line must outlive the installation.
void InstallProgress(ProgressLine* line, bool batches_add_total);

/// InstallProgress for a scope: installs `line` on construction; on destruction finishes it and
/// removes it (a program's main holds one over its runs).
class ScopedProgress {
 public:
  ScopedProgress(ProgressLine* line, bool batches_add_total) : line_(line) {
    InstallProgress(line_, batches_add_total);
  }
  ~ScopedProgress() {
    line_->Finish();
    InstallProgress(nullptr, false);
  }
  ScopedProgress(const ScopedProgress&) = delete;
  ScopedProgress& operator=(const ScopedProgress&) = delete;

 private:
  ProgressLine* line_;
};

/// steady_clock seconds, for ProgressLine::Clock.
double SteadySeconds();

}  // namespace lipmwalk::exec
