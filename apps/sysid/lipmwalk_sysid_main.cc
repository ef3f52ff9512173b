// lipmwalk-sysid LOG... --out DIR [--base fixed|free] [--heldout LOG]... [--iterations N]
//                [--no-servo] [--no-offsets] [--no-static] [--polish N] [--backlash-passes N]
//                [--replays N] [--quiet]
//
// Fits the simulated robot's servo and variation parameters to cycle records (doc/record.md;
// written by lipmwalk-lola --record or lipmwalk-sim --record) so that the simulator, driven by
// the logged commands, reproduces the logged measurements (src/sysid/sysid.h, doc/sysid.md).
// Records of a robot held in the air (`# base: fixed`) fit the leg servos and the delay; records
// on the floor (`# base: free`) fit the encoder offsets and the IMU tilt. --base gives the base of
// records that do not say (a robot's record does not). --heldout LOG: a record that is not
// fitted, only predicted with the nominal and the fitted robot. --no-servo / --no-offsets leave
// out the servo scales (stage 1b) / the offsets and IMU tilt (stages 0 and 2). Floor records with
// quasi-static holds (a floor excitation: scenarios/sysid/floor_excite.yaml, lipmwalk-lola
// --excite-floor) fit the offsets and the IMU tilt by the static solve (stage 0,
// src/sysid/static_fit.h); --no-static fits them on the replays instead; --polish N (default 15,
// 0: none) fits the directions the holds leave undetermined by N Levenberg-Marquardt iterations on
// the replays of every log. --backlash-passes N (default 2, 0: none): stage 1c, the legs' backlash
// from a scan of its range on the air records' chirp (sysid::ProfileBacklash). --replays N
// (default 1): each held-out or --predict residual as the mean over N replays from initial
// postures drawn within the encoder's step (sysid::PredictMean). --predict FILE fits
// nothing: it prints each record's residual on the nominal robot and on the robot_variation FILE.
//
// Writes DIR/robot_variation.yaml (a scenario's `robot_variation` map), DIR/fit.json and
// DIR/fit.md (the fitted values, the residual RMS before and after per joint group).
// Exit status: 0 done, 1 failed, 2 bad arguments or records. Command line: src/cli/cli.h.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli.h"
#include "sysid/sysid.h"

namespace {

bool WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lipmwalk;
  namespace cli = lipmwalk::cli;
  std::vector<std::string> fit_paths, heldout_paths;
  std::string out_dir, base_fallback, predict_path;
  bool quiet = false, no_servo = false, no_offsets = false, no_static = false;
  sysid::FitOptions options;
  CLI::App app(
      "Fits the simulated robot's servo and variation parameters to cycle records (doc/record.md) "
      "so that the simulator, driven by the logged commands, reproduces the logged measurements "
      "(doc/sysid.md). Writes DIR/robot_variation.yaml, DIR/fit.json and DIR/fit.md.",
      "lipmwalk-sysid");
  cli::Setup(&app, "Exit status: 0 done, 1 failed, 2 bad arguments or records.");
  app.add_option("LOG", fit_paths, "Cycle records to fit")->required()->type_name("FILE");
  app.add_option("--out", out_dir, "Output directory (required unless --predict)")
      ->type_name("DIR");
  app.add_option("--base", base_fallback,
                 "The base of records that do not say (# base:): fixed (held in the air) or free")
      ->check(CLI::IsMember({"fixed", "free"}))
      ->type_name("BASE");
  app.add_option("--heldout", heldout_paths,
                 "A record that is not fitted, only predicted (repeatable)")
      ->allow_extra_args(false)
      ->type_name("FILE");
  app.add_option("--iterations", options.servo_iterations, "Servo fit iterations")
      ->transform(cli::Integer(1, 100000));
  app.add_option("--polish", options.polish_iterations,
                 "Levenberg-Marquardt iterations on the replays of every log (0: none)")
      ->transform(cli::Integer(0, 100000));
  app.add_option("--backlash-passes", options.backlash_passes,
                 "Stage 1c: scans of the backlash on the air records' chirp (0: none)")
      ->transform(cli::Integer(0, 100));
  int replays = 1;
  app.add_option("--replays", replays,
                 "Held-out and --predict residuals: mean over this many replays from initial "
                 "postures within the encoder's step")
      ->transform(cli::Integer(1, 1000));
  app.add_option("--predict", predict_path,
                 "Fit nothing: each record's residual on the nominal robot and on this "
                 "robot_variation file")
      ->type_name("FILE");
  app.add_flag("--no-servo", no_servo, "Leave out the servo scales (stage 1b)");
  app.add_flag("--no-offsets", no_offsets, "Leave out the offsets and IMU tilt (stages 0 and 2)");
  app.add_flag("--no-static", no_static, "Fit the offsets on the replays, not by the static solve");
  app.add_flag("--quiet", quiet, "No progress, no report on stdout");
  if (const int status = cli::Parse(app, argc, argv); status >= 0) return status;
  if (out_dir.empty() && predict_path.empty()) return cli::UsageError(app, "--out DIR is required");
  options.fit_servo = !no_servo;
  options.fit_offsets = !no_offsets;
  options.fit_static = !no_static;

  const auto load = [&](const std::string& path) {
    sysid::Log log;
    log.name = path;
    log.rec = record::ReadRecord(path);
    log.fixed_base = sysid::IsFixedBase(log.rec, path, base_fallback);
    if (log.rec.rows.empty()) throw record::RecordError(path + ": no rows");
    return log;
  };
  std::vector<sysid::Log> logs, heldout;
  try {
    for (const std::string& p : fit_paths) logs.push_back(load(p));
    for (const std::string& p : heldout_paths) heldout.push_back(load(p));
  } catch (const std::exception& e) {
    return cli::InputError(app, e.what());
  }
  if (!predict_path.empty()) {
    // no fit: the residual of every record on the nominal robot and on the given one
    try {
      const sim::RobotVariation v =
          sim::LoadRobotVariationFile(predict_path, sim::DefaultProfileDir());
      for (const sysid::Log& l : logs) {
        for (const auto& [label, var] :
             {std::pair<const char*, const sim::RobotVariation*>{"nominal", nullptr},
              {"given", &v}}) {
          const sysid::Residual r = sysid::PredictMean(
              l, var != nullptr ? *var : sim::RobotVariation{}, options, replays);
          std::printf(
              "%s, %s robot: cost %.4g, legs %.3f mrad (left %.3f, right %.3f), torso "
              "angles %.3f mrad, FSRs %.4f kg\n",
              l.name.c_str(), label, r.cost, 1e3 * r.legs_rad, 1e3 * r.left_leg_rad,
              1e3 * r.right_leg_rad, 1e3 * r.torso_angles_rad, r.fsr_kg);
        }
      }
    } catch (const std::exception& e) {
      return cli::InputError(app, e.what());
    }
    return 0;
  }
  if (!quiet) options.log = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };

  try {
    const sysid::FitResult fit = sysid::Fit(logs, options);
    std::vector<std::pair<std::string, sysid::Residual>> predicted, nominal;
    for (const sysid::Log& l : heldout) {
      predicted.emplace_back(l.name, sysid::PredictMean(l, fit.variation, options, replays));
      nominal.emplace_back(l.name, sysid::PredictMean(l, sim::RobotVariation{}, options, replays));
    }
    std::filesystem::create_directories(out_dir);
    const std::filesystem::path dir(out_dir);
    const std::string md = sysid::FitMarkdown(fit, predicted, nominal);
    if (!WriteFile((dir / "robot_variation.yaml").string(), sysid::VariationYaml(fit.variation)) ||
        !WriteFile((dir / "fit.json").string(), sysid::FitJson(fit, predicted, nominal)) ||
        !WriteFile((dir / "fit.md").string(), md)) {
      return cli::Failure(app, "cannot write to " + out_dir);
    }
    if (!quiet) std::printf("%s", md.c_str());
    std::printf("wrote %s/robot_variation.yaml, %s/fit.json, %s/fit.md\n", out_dir.c_str(),
                out_dir.c_str(), out_dir.c_str());
  } catch (const std::exception& e) {
    return cli::Failure(app, e.what());
  }
  return 0;
}
