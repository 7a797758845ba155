#include "axo/ident/muscle/session_calibration.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "axo/ident/base/pack_quality.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/output_guard.hpp"
#include "axo/ident/io/output_lock.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/io/value_checks.hpp"
#include "axo/ident/muscle/calibration_checkpoint.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/muscle/muscle_pack.hpp"
#include "axo/ident/muscle/muscle_prior.hpp"
#include "axo/ident/run/interrupt.hpp"

namespace axo::ident {

namespace {

std::string printf_text(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

/// Removes a distributed run's start files (and the folder, if that leaves it empty): never
/// anything else a user may keep there.
std::size_t remove_start_checkpoints(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return 0;
  std::size_t removed = 0;
  for (const auto& f : fs::directory_iterator(folder)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("start-", 0) == 0 && f.path().extension() == ".json" &&
        is_calibration_checkpoint(f.path().string()))
      removed += fs::remove(f.path()) ? 1 : 0;
  }
  if (fs::is_empty(folder, ec)) fs::remove(folder, ec);
  return removed;
}

}  // namespace

namespace {

/// The settings of the request's method and model, with the configuration's search settings and
/// (cmaes-lm only) a population prior from earlier packs.
CalibrationRunSettings request_settings(const SessionCalibrationRequest& r,
                                        const MuscleFitConfig& config) {
  CalibrationRunSettings s = calibration_settings(r.method, r.model, r.overrides, config.search);
  if (!r.prior_packs.empty()) {
    if (s.method != "cmaes-lm")
      throw std::invalid_argument("--prior: only cmaes-lm starts from a prior, not " + s.method);
    const MusclePrior prior = muscle_prior_from_packs(r.prior_packs, config.setup);
    s.cmaes.initial_mean = prior.mean;
    s.cmaes.initial_steps = prior.spread;
  }
  return s;
}

/// Each exercise's alignment, in words.
void tell_alignments(const CalibrationData& data,
                     const std::function<void(const std::string&)>& tell) {
  for (const auto& e : data.exercises)
    tell(printf_text("%s (%s): Kin-Com start %.4f s after the first EMG sample (%s)",
                     e.name.c_str(), e.fit ? "fit" : "validate", e.alignment.offset_s,
                     e.offset_from_manifest ? "manifest"
                                            : ("found, peak " + std::to_string(e.alignment.peak) +
                                               ", margin " + std::to_string(e.alignment.margin))
                                                  .c_str()));
}

/// The interrupted run in words: how far it got, what the checkpoint keeps.
std::string interruption_text(const CalibrationRun& run, const CalibrationRunSettings& s,
                              const std::string& checkpoint_path) {
  const bool kept = !run.starts.empty() || !run.interrupted_partial.empty();
  std::string text = printf_text(
      "interrupted after %zu of %d starts%s; no pack written", run.starts.size(), s.starts,
      run.interrupted_partial.empty() ? "" : (", " + run.interrupted_partial).c_str());
  text += kept ? "; the checkpoint " + checkpoint_path + " keeps it: run the same command to resume"
               : std::string("; nothing had finished: the same command starts afresh");
  return text;
}

/// The pack's figures in words.
void tell_result(const CalibrationRun& run, const nlohmann::json& pack,
                 const std::function<void(const std::string&)>& say) {
  // NMSE to 4 decimals (the report's precision); null (no such exercises) as "none".
  const auto nmse_text = [](const nlohmann::json& v) {
    return v.is_number() ? printf_text("%.4f", v.get<double>()) : std::string("none");
  };
  // Starts numbered from 1, as the progress lines number them ("start 1/4").
  say(printf_text("best objective %.5g N^2 m^2 (start %d of %zu); fit NMSE %s, validation NMSE %s",
                  run.starts[run.best].best.objective, run.starts[run.best].start + 1,
                  run.starts.size(), nmse_text(pack["fit"]["nmse"]).c_str(),
                  nmse_text(pack["validation"]["nmse"]).c_str()));
  if (const nlohmann::json& z = pack["kincom_zero_readings"];
      z.is_object() && z["zero_samples"].get<std::size_t>() > 0)
    say(
        printf_text("the Kin-Com read 0 N on %.1f %% of the fit samples, %.4g N^2 m^2 of the "
                    "objective; MSE where it read %.4g N^2 m^2",
                    100 * z["fraction"].get<double>(), z["fit_mse_at_zeros_Nm2"].get<double>(),
                    z["fit_mse_where_read_Nm2"].get<double>()));
}

/// The finished calibration's pack: written (and the checkpoint removed, a rerun computes afresh)
/// unless it is poor and not accepted; then the finished starts stay in the checkpoint (written
/// after each start), so the same command with --accept-poor writes the pack at once.
SessionCalibrationOutcome finish(const SessionCalibrationRequest& r, const CalibrationRun& run,
                                 const nlohmann::json& pack, const std::string& checkpoint_path,
                                 bool spread, const std::function<void(const std::string&)>& say) {
  const PackQuality quality = assess_pack_quality(pack, models::PackKind::muscle);
  const bool write = !quality.poor || r.accept_poor;
  if (write) {
    write_file_atomically(r.out, pack.dump(2) + "\n");
    if (spread)
      remove_start_checkpoints(checkpoint_path);
    else
      std::filesystem::remove(checkpoint_path);
  }
  tell_result(run, pack, say);
  const std::string verdict = quality_verdict_line(quality, write);
  if (write) say("wrote " + r.out);
  say(write ? verdict : verdict + " (the finished calibration is kept in " + checkpoint_path + ")");
  return {false, "", !write, verdict};
}

}  // namespace

SessionCalibrationOutcome calibrate_session(const SessionCalibrationRequest& r,
                                            const std::function<void(const std::string&)>& say) {
  // Everything that can be refused is checked before the alignment and the calibration (the
  // outputs, their folders included, by check_outputs below).
  MuscleFitConfig config = load_muscle_fit_config(r.model, r.config_path);
  const CalibrationRunSettings s = request_settings(r, config);
  config.setup.thesis_emg_mode = r.thesis_emg_mode;
  std::vector<std::string> files = session_files(read_session_manifest(r.session));
  if (!r.config_path.empty()) files.push_back(r.config_path);
  files.insert(files.end(), r.prior_packs.begin(), r.prior_packs.end());
  const StartDistribution& d = r.distribution ? *r.distribution : single_process();
  const bool spread = d.size() > 1, root = d.rank() == 0;
  // One process: one checkpoint file; a job of several: a folder with one file per start.
  const std::string checkpoint_path =
      !r.checkpoint.empty() ? r.checkpoint : r.out + (spread ? ".checkpoints" : ".checkpoint.json");
  // No output is an input (output_guard.hpp), and --restart removes only a checkpoint.
  if (spread) {
    check_outputs({{"--out", r.out}}, files);
    check_output_folder("--checkpoint", checkpoint_path, {}, files);
  } else {
    check_outputs({{"--out", r.out}, {"--checkpoint", checkpoint_path}}, files);
    std::error_code ec;
    if (r.restart && std::filesystem::exists(checkpoint_path, ec) &&
        !is_calibration_checkpoint(checkpoint_path))
      throw InputError(checkpoint_path, 0,
                       "--restart: not a checkpoint of this tool, so not removed; nothing was "
                       "done (choose another --checkpoint)");
  }
  // One run per output and checkpoint (output_lock.hpp): the job's first process holds both.
  std::optional<OutputLock> out_lock, checkpoint_lock;
  if (root) {
    out_lock.emplace("--out", r.out);
    checkpoint_lock.emplace("--checkpoint", checkpoint_path);
  }
  // Hashed once, before anything is read: the checkpoint's identity and the pack record the same.
  const std::vector<models::PackInput> inputs = hashed_inputs(files);
  const std::function<void(const std::string&)> tell = [&](const std::string& line) {
    if (root) say(line);
  };
  const nlohmann::json identity =
      calibration_identity(s, r.model, r.thesis_emg_mode, config.source, inputs);
  if (r.restart) {
    if (root && (spread ? remove_start_checkpoints(checkpoint_path) > 0
                        : std::filesystem::remove(checkpoint_path)))
      tell("restart: removed the checkpoint " + checkpoint_path);
    d.barrier();  // no process reads a checkpoint before it is gone
  }
  const CalibrationCheckpoint resume =
      spread ? CalibrationCheckpoint{} : read_calibration_checkpoint(checkpoint_path, identity);
  throw_if_stop_requested();
  const CalibrationData data = load_calibration_data(r.session, config.setup, config.alignment);
  for (const std::string& w : data.warnings) tell(w);
  tell_alignments(data, tell);
  if (const std::string kept = checkpoint_summary(resume); !kept.empty())
    tell("resumed: " + kept + ", read from " + checkpoint_path);
  if (!r.prior_packs.empty())
    tell(printf_text("prior: the CMA-ES starts from the mean and spread of %zu earlier pack%s",
                     r.prior_packs.size(), r.prior_packs.size() == 1 ? "" : "s"));
  if (spread)
    tell(printf_text("%d starts over %d processes (start k on rank k mod %d)", s.starts, d.size(),
                     d.size()));
  const ReferenceMuscleObjective problem(data);
  if (!resume.finished.empty() || resume.partial.is_object()) {
    // What was read back is checked against the data before it is trusted.
    const FastMuscleObjective fast(data);
    check_resumed_state(resume, MuscleOptimizerAdaptor(fast, data.setup));
  }
  const CalibrationRun run =
      spread ? run_calibration_distributed(problem, s, checkpoint_path, identity, d, stop_flag(),
                                           progress_mode_for(2, r.quiet))
             : run_calibration(problem, s, resume, stop_flag(), progress_mode_for(2, r.quiet));
  if (spread && run.resumed_from > 0)
    tell(printf_text("resumed: %d finished start%s, read from %s", run.resumed_from,
                     run.resumed_from == 1 ? "" : "s", checkpoint_path.c_str()));
  if (run.interrupted) return {true, interruption_text(run, s, checkpoint_path), false, ""};
  if (!root) return {};  // rank 0 writes the pack
  const Provenance prov{"axo-fit-muscle", r.command, iso_time_now(), inputs};
  return finish(r, run, muscle_pack(problem, run, s, prov), checkpoint_path, spread, say);
}

}  // namespace axo::ident
