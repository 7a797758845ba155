// axo-fit-muscle: calibrate Hill muscle models from a Kin-Com + Myo session.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/session_calibration.hpp"
#include "axo/ident/optim/solver_logging.hpp"
#include "axo/ident/run/interrupt.hpp"
#ifdef AXO_HAVE_MPI
#include "axo/ident/run/mpi_start_distribution.hpp"
#endif

using namespace axo;

namespace {

struct Options {
  std::string session, model = "2-muscle", optimizer = "cmaes-lm", out, checkpoint;
  std::string config_path, emg_mode = "causal";
  std::vector<std::string> prior;
  bool restart = false, quiet = false, json = false, accept_poor = false;
  /// What the options give; the method's defaults fill the rest (ident::calibration_settings).
  ident::CalibrationOverrides overrides;
};

void add_options(CLI::App& app, Options& o) {
  o.overrides.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--session", o.session,
                 "Session manifest (docs/reference/formats.md#session-manifests)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--model", o.model, "2-muscle or 4-muscle (thesis channel map)")
      ->check(CLI::IsMember({"2-muscle", "4-muscle"}))
      ->capture_default_str();
  std::string methods_help;
  std::vector<std::string> method_names;
  for (const auto& m : ident::optimization_methods()) {
    methods_help += std::string(methods_help.empty() ? "" : "; ") + m.name + ": " + m.description;
    method_names.push_back(m.name);
  }
  o.optimizer = method_names.front();
  app.add_option("--optimizer", o.optimizer, methods_help)
      ->check(CLI::IsMember(method_names))
      ->capture_default_str();
  app.add_option("--starts", o.overrides.starts,
                 "Multistart count (default: cmaes-lm and pso-lm 1; pso and nlopt 200, as the "
                 "thesis)")
      ->check(cli::count_from(1, 100000));
  app.add_option("--polish-iterations", o.overrides.polish_iterations,
                 "cmaes-lm, pso-lm: Levenberg-Marquardt iterations per polish (a 4-muscle "
                 "cmaes-lm start polishes twice when the recombination of its candidates muscle "
                 "by muscle fits better than the best of them, and keeps the better end; default: "
                 "the configuration's search.<model>.polish.iterations, 100)")
      ->check(cli::count_from(1, 100000));
  app.add_option("--seed", o.overrides.seed, "Seed of the whole run")->capture_default_str();
  app.add_option("--threads", o.overrides.threads,
                 "Threads evaluating the swarm (default: all cores; results do not depend on it)")
      ->check(cli::count_from(1, 1024))
      ->capture_default_str();
  app.add_option("--particles", o.overrides.particles, "PSO particles")
      ->check(CLI::Range(2, 10000))
      ->capture_default_str();
  app.add_option("--generations", o.overrides.generations,
                 "PSO generations (default 500, PaGMO's and the thesis's)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--evaluations", o.overrides.evaluations,
                 "Evaluations per start: cmaes-lm's CMA-ES (default: the configuration's "
                 "search.<model>.cmaes.max_evaluations, 10000 for 2-muscle, 120000 for 4-muscle) "
                 "or the methods counted in "
                 "evaluations, NLopt (default 2000)")
      ->check(cli::count_from(1, 1000000000));
  app.add_option("--checkpoint", o.checkpoint,
                 "Checkpoint file (default: OUT.checkpoint.json), rewritten after each finished "
                 "start and removed once the pack is written; under MPI a folder (default: "
                 "OUT.checkpoints) with one file per start");
  cli::add_json_flag(app, o.json);
  app.add_flag("--restart", o.restart, "Discard an existing checkpoint and start afresh");
  app.add_flag("--accept-poor", o.accept_poor,
               "Write the pack even when it is poor (a validation exercise, the pooled "
               "validation, or without validation exercises the fit, below the requirement NMSE "
               "0.75; a parameter on a bound or poorly identified), marked poor in its quality: "
               "the runtime and axo-arm refuse it unless given --allow-poor-pack. Without it a "
               "poor pack is not written (exit 3) and the finished calibration stays in the "
               "checkpoint, so the same command with --accept-poor writes it at once");
  app.add_flag("--quiet", o.quiet, "No progress lines");
  app.add_option(
         "--emg-mode", o.emg_mode,
         "causal (the runtime's chain) or thesis (Fourier resampling to the Kin-Com grid, to "
         "reproduce the thesis; the runtime refuses such packs)")
      ->check(CLI::IsMember({"causal", "thesis"}))
      ->capture_default_str();
  app.add_option("--config", o.config_path,
                 "JSON merged over configs/fit-muscle.json (channel map, bounds, alignment)")
      ->check(CLI::ExistingFile);
  app.add_option("--prior", o.prior,
                 "Earlier wearers' muscle packs of the model: cmaes-lm's CMA-ES starts at their "
                 "mean with their spread as its steps (a population prior; the objective is "
                 "unchanged)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", o.out, "Muscle pack to write (atomically)")->required();
}

ident::SessionCalibrationRequest request(const Options& o,
                                         const ident::StartDistribution& processes, int argc,
                                         char** argv) {
  ident::SessionCalibrationRequest r;
  r.session = o.session;
  r.model = o.model;
  r.method = o.optimizer;
  r.overrides = o.overrides;
  r.thesis_emg_mode = o.emg_mode == "thesis";
  r.config_path = o.config_path;
  r.prior_packs = o.prior;
  r.out = o.out;
  r.checkpoint = o.checkpoint;
  r.restart = o.restart;
  r.accept_poor = o.accept_poor;
  r.quiet = o.quiet;
  r.distribution = &processes;
  // The recorded command leaves out --threads: the result does not depend on it, and two runs
  // that differ only there must give the same pack, checksum included.
  r.command = ident::command_line_without(argc, argv, "--threads");
  return r;
}

/// The calibration, its lines on stdout (or, with --json, collected into the document written
/// after the pack); returns the exit code.
int calibrate(const Options& o, const ident::StartDistribution& processes, int argc, char** argv) {
  const bool root = processes.rank() == 0;
  try {
    std::vector<std::string> lines;
    const ident::SessionCalibrationOutcome outcome =
        ident::calibrate_session(request(o, processes, argc, argv), [&](const std::string& line) {
          if (o.json) {
            lines.push_back(line);
            return;
          }
          std::printf("%s\n", line.c_str());
          std::fflush(stdout);
        });
    if (outcome.interrupted) {
      if (!root) return cli::kInterrupted;
      return cli::report_failure(o.json, "axo-fit-muscle", outcome.interruption, cli::kInterrupted);
    }
    if (outcome.poor_not_written) {
      if (!root) return cli::kVerdictFails;
      if (!o.json) return cli::kVerdictFails;  // the verdict line was the last on stdout
      return cli::report_failure(o.json, "axo-fit-muscle", outcome.verdict, cli::kVerdictFails);
    }
    if (o.json && root)
      cli::print_json(
          {{"pack_file", o.out}, {"messages", lines}, {"pack", ident::read_pack_file(o.out)}});
  } catch (const ident::Interrupted&) {
    return cli::report_failure(o.json && root, "axo-fit-muscle",
                               "interrupted before the calibration; nothing written",
                               cli::kInterrupted);
  } catch (const ident::DistributedRunError& e) {
    // Every process knows it (gathered): said once.
    if (!root) return cli::kBadInput;
    return cli::report_failure(o.json, "axo-fit-muscle", e.what(), cli::kBadInput);
  } catch (const std::exception& e) {
    // Only this process knows it: said with its rank, and the job ended (the others could be
    // waiting for this one).
    cli::report_failure(
        o.json && processes.size() == 1, "axo-fit-muscle",
        e.what() + (processes.size() > 1 ? " (" + processes.label() + ")" : std::string()),
        cli::kBadInput);
    processes.abort(cli::kBadInput);
    return cli::kBadInput;
  }
  return cli::kSuccess;
}

/// An option that acts only with some optimizers, given with another, is named on stderr: the
/// run goes on as asked, and the user knows the option did nothing.
void warn_ignored_options(const CLI::App& app, const std::string& optimizer) {
  struct OnlyWith {
    const char* option;
    std::vector<std::string> optimizers;
  };
  const OnlyWith rules[] = {{"--particles", {"pso", "pso-lm"}},
                            {"--generations", {"pso", "pso-lm"}},
                            {"--polish-iterations", {"cmaes-lm", "pso-lm"}},
                            {"--evaluations", {"cmaes-lm", "nlopt"}}};
  for (const auto& r : rules) {
    if (app.count(r.option) == 0 ||
        std::find(r.optimizers.begin(), r.optimizers.end(), optimizer) != r.optimizers.end())
      continue;
    std::string with;
    for (const auto& m : r.optimizers) with += (with.empty() ? "" : " or ") + m;
    std::fprintf(stderr,
                 "axo-fit-muscle: warning: %s has no effect with --optimizer %s (only %s)\n",
                 r.option, optimizer.c_str(), with.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "axo-fit-muscle: aligns each Kin-Com exercise to the Myo clock, runs the EMG chain "
      "(causal mode) and calibrates the Hill muscle parameters "
      "(docs/reference/model.md#emg-to-muscle-activation) with "
      "our CMA-ES polished by Ceres Levenberg-Marquardt (default), our PSO polished, the "
      "thesis's PSO multistart, or NLopt, writing a muscle pack. Interrupted runs resume from the "
      "checkpoint with the same command; a checkpoint of other data or settings is refused. "
      "Under mpirun (or srun) the starts are spread over the processes and the pack is the "
      "single process's (built with Open MPI)."};
  app.footer(cli::exit_codes_footer(
      "the calibration ran but its pack is poor, and was not written (--accept-poor)"));
  cli::add_version_flag(app, "axo-fit-muscle");
  Options o;
  add_options(app, o);
  if (const int code = cli::parse(app, argc, argv); code >= 0) return code;
  warn_ignored_options(app, o.optimizer);
  ident::quiet_solver_logging();
  // Under an MPI launcher the starts are spread over the job's processes (MPI initialised here,
  // after the options, so --help and usage errors need no MPI).
  std::unique_ptr<ident::StartDistribution> job;
#ifdef AXO_HAVE_MPI
  if (ident::launched_by_mpi()) {
    try {
      job = std::make_unique<ident::MpiStartDistribution>(&argc, &argv);
    } catch (const std::exception& e) {
      std::cerr << "axo-fit-muscle: " << e.what() << "\n";
      return cli::kBadInput;
    }
  }
#endif
  const ident::StartDistribution& processes = job ? *job : ident::single_process();
  ident::install_interrupt_handlers("axo-fit-muscle");
  return calibrate(o, processes, argc, argv);
}
