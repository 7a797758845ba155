// axo-fit-muscle: calibrate Hill muscle models from a Kin-Com + Myo session.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <thread>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "axo/ident/motor/parameter_estimate.hpp"
#include "axo/ident/muscle/muscle_pack.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "cli_conventions.hpp"

using namespace axo;

int main(int argc, char** argv) {
  CLI::App app{
      "axo-fit-muscle: aligns each Kin-Com exercise to the Myo clock, runs the EMG chain "
      "(causal mode) and calibrates the Hill muscle parameters "
      "(docs/reference/model.md#emg-to-muscle-activation) with "
      "our CMA-ES polished by Ceres Levenberg-Marquardt (default), our PSO polished, the "
      "thesis's PSO multistart, or NLopt, writing a muscle pack. Interrupted runs resume from the "
      "checkpoint with the same command; a checkpoint of other data or settings is refused."};
  app.footer(cli::exit_codes_footer());
  std::string session, model = "2-muscle", optimizer = "cmaes-lm", out, checkpoint;
  // What the options give; the method's defaults fill the rest (ident::calibration_settings).
  ident::CalibrationOverrides o;
  o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--session", session,
                 "Session manifest (docs/reference/formats.md#session-manifests)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--model", model, "2-muscle or 4-muscle (thesis channel map)")
      ->check(CLI::IsMember({"2-muscle", "4-muscle"}))
      ->capture_default_str();
  std::string methods_help;
  std::vector<std::string> method_names;
  for (const auto& m : ident::optimization_methods()) {
    methods_help += std::string(methods_help.empty() ? "" : "; ") + m.name + ": " + m.description;
    method_names.push_back(m.name);
  }
  optimizer = method_names.front();
  app.add_option("--optimizer", optimizer, methods_help)
      ->check(CLI::IsMember(method_names))
      ->capture_default_str();
  app.add_option("--starts", o.starts,
                 "Multistart count (default: cmaes-lm and pso-lm 1; pso and nlopt 200, as the "
                 "thesis)")
      ->check(cli::count_from(1, 100000));
  app.add_option("--polish-iterations", o.polish_iterations,
                 "cmaes-lm, pso-lm: Levenberg-Marquardt iterations per start")
      ->check(cli::count_from(1, 100000))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the whole run")->capture_default_str();
  app.add_option("--threads", o.threads,
                 "Threads evaluating the swarm (default: all cores; results do not depend on it)")
      ->check(cli::count_from(1, 1024))
      ->capture_default_str();
  app.add_option("--particles", o.particles, "PSO particles")
      ->check(CLI::Range(2, 10000))
      ->capture_default_str();
  app.add_option("--generations", o.generations,
                 "PSO generations (default 500, PaGMO's and the thesis's)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--evaluations", o.evaluations,
                 "Evaluations per start: cmaes-lm's CMA-ES (default 5000 for 2-muscle, 20000 "
                 "for 4-muscle) or the methods counted in evaluations, NLopt (default 2000)")
      ->check(cli::count_from(1, 1000000000));
  app.add_option("--checkpoint", checkpoint,
                 "Checkpoint file (default: OUT.checkpoint.json), rewritten after each finished "
                 "start and removed once the pack is written");
  bool restart = false, quiet = false;
  app.add_flag("--restart", restart, "Discard an existing checkpoint and start afresh");
  app.add_flag("--quiet", quiet, "No progress lines");
  std::string config_path, emg_mode = "causal";
  app.add_option(
         "--emg-mode", emg_mode,
         "causal (the runtime's chain) or thesis (Fourier resampling to the Kin-Com grid, to "
         "reproduce the thesis; the runtime refuses such packs)")
      ->check(CLI::IsMember({"causal", "thesis"}))
      ->capture_default_str();
  app.add_option("--config", config_path,
                 "JSON merged over configs/fit-muscle.json (channel map, bounds, alignment)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "Muscle pack to write (atomically)")->required();
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  ident::quiet_solver_logging();
  ident::install_interrupt_handlers("axo-fit-muscle");
  try {
    // Everything that can be refused is checked before the alignment and the calibration: the
    // output folder, the options, the configuration, the manifest and its files, the checkpoint.
    const std::filesystem::path parent = std::filesystem::path(out).parent_path();
    ident::check_folder_writable(parent.empty() ? "." : parent.string());
    const ident::CalibrationRunSettings s = ident::calibration_settings(optimizer, model, o);
    ident::MuscleFitConfig config = ident::load_muscle_fit_config(model, config_path);
    config.setup.thesis_emg_mode = emg_mode == "thesis";
    std::vector<std::string> inputs = ident::session_files(ident::read_session_manifest(session));
    if (!config_path.empty()) inputs.push_back(config_path);
    const std::string checkpoint_path = checkpoint.empty() ? out + ".checkpoint.json" : checkpoint;
    if (restart && std::filesystem::remove(checkpoint_path))
      std::printf("restart: removed the checkpoint %s\n", checkpoint_path.c_str());
    const ident::CalibrationCheckpoint resume = ident::read_calibration_checkpoint(
        checkpoint_path, ident::calibration_identity(s, model, config.setup.thesis_emg_mode,
                                                     config.source, ident::input_records(inputs)));
    ident::throw_if_stop_requested();
    const ident::CalibrationData data =
        ident::load_calibration_data(session, config.setup, config.alignment);
    for (const auto& e : data.exercises)
      std::printf("%s (%s): Kin-Com start %.4f s after the first EMG sample (%s)\n", e.name.c_str(),
                  e.fit ? "fit" : "validate", e.alignment.offset_s,
                  e.offset_from_manifest ? "manifest"
                                         : ("found, peak " + std::to_string(e.alignment.peak) +
                                            ", margin " + std::to_string(e.alignment.margin))
                                               .c_str());
    if (const std::string kept = ident::checkpoint_summary(resume); !kept.empty())
      std::printf("resumed: %s, read from %s\n", kept.c_str(), checkpoint_path.c_str());
    std::fflush(stdout);
    const ident::MuscleCalibrationProblem problem(data);
    const ident::CalibrationRun run = ident::run_calibration(problem, s, resume, ident::stop_flag(),
                                                             ident::progress_mode_for(2, quiet));
    if (run.interrupted) {
      const bool kept = !run.starts.empty() || !run.interrupted_partial.empty();
      std::fprintf(stderr, "axo-fit-muscle: interrupted after %zu of %d starts%s; no pack written",
                   run.starts.size(), s.starts,
                   run.interrupted_partial.empty() ? "" : (", " + run.interrupted_partial).c_str());
      if (kept)
        std::fprintf(stderr, "; the checkpoint %s keeps it: run the same command to resume\n",
                     checkpoint_path.c_str());
      else
        std::fprintf(stderr, "; nothing had finished: the same command starts afresh\n");
      return cli::kInterrupted;
    }
    // The recorded command leaves out --threads: the result does not depend on it, and two runs
    // that differ only there must give the same pack, checksum included.
    ident::Provenance prov{"axo-fit-muscle", ident::command_line_without(argc, argv, "--threads"),
                           ident::iso_time_now(), inputs};
    const nlohmann::json pack = ident::muscle_pack(problem, run, s, prov);
    ident::write_file_atomically(out, pack.dump(2) + "\n");
    std::filesystem::remove(checkpoint_path);  // the run is finished: a rerun computes afresh
    std::printf(
        "best objective %.5g N^2 m^2 (start %d); fit NMSE %s, validation NMSE %s\nwrote %s\n",
        run.starts[run.best].best.objective, run.starts[run.best].start,
        pack["fit"]["nmse"].dump().c_str(), pack["validation"]["nmse"].dump().c_str(), out.c_str());
  } catch (const ident::Interrupted&) {
    std::fprintf(stderr, "axo-fit-muscle: interrupted before the calibration; nothing written\n");
    return cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-fit-muscle: " << e.what() << "\n";
    return cli::kBadInput;
  }
  return cli::kSuccess;
}
