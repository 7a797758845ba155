// axo._axo fits: the motor fits, the muscle calibration and the validation, as the commands run
// them (the same library calls, the same options), interruptible with Ctrl-C and reporting
// progress to a callback; and reading and verifying packs.
#include <filesystem>
#include <random>
#include <thread>

#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/json_schema_check.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/motor_fit_run.hpp"
#include "axo/ident/muscle/session_calibration.hpp"
#include "axo/ident/validate/pack_validation.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/models/pack/pack_signature.hpp"
#include "bindings.hpp"
#include "interruptible.hpp"
#include "json_bridge.hpp"
#include "numpy_arrays.hpp"

namespace axo::python {

namespace {

namespace fs = std::filesystem;

/// One scored record: its figures and its measured, modelled and residual series.
py::dict record_dict(ident::ValidatedRecord r) {
  std::vector<double> residual(r.measured.size());
  for (std::size_t k = 0; k < residual.size(); ++k) residual[k] = r.measured[k] - r.modelled[k];
  py::dict d;
  d["name"] = r.name;
  d["signal"] = r.signal;
  d["unit"] = r.unit;
  d["nmse"] = r.nmse;
  d["rms"] = r.rms;
  d["time_s"] = to_numpy(std::move(r.time_s));
  d["measured"] = to_numpy(std::move(r.measured));
  d["modelled"] = to_numpy(std::move(r.modelled));
  d["residual"] = to_numpy(std::move(residual));
  return d;
}

py::dict validation_dict(ident::PackValidation v) {
  py::dict d;
  d["pack_path"] = v.pack_path;
  d["kind"] = models::to_string(v.kind);
  d["requirement"] = v.requirement;
  d["pooled_nmse"] = v.pooled_nmse;
  d["pooled_rms"] = v.pooled_rms;
  d["passes"] = v.every_verdict_passes();
  d["records_failing"] = v.records_failing();
  py::list recs;
  for (auto& r : v.records) recs.append(record_dict(std::move(r)));
  d["records"] = recs;
  return d;
}

ident::Provenance python_provenance(const std::string& what) {
  return {"axo (Python) " + what, "axo." + what, ident::iso_time_now(), {}};
}

std::optional<ident::JointFitMethod> parse_method(const std::string& m) {
  if (m == "auto") return std::nullopt;
  if (m == "one-stage") return ident::JointFitMethod::one_stage;
  if (m == "two-stage") return ident::JointFitMethod::two_stage;
  throw py::value_error("method: '" + m + "' is not one of auto, one-stage, two-stage");
}

struct FitResult {
  nlohmann::json pack;
  std::string summary;
  ident::PackValidation on_fit_logs;
};

py::dict fit_result_dict(FitResult r) {
  py::dict d;
  d["pack"] = to_python(r.pack);
  d["summary"] = r.summary;
  py::list recs;
  for (auto& rec : r.on_fit_logs.records) recs.append(record_dict(std::move(rec)));
  d["records"] = recs;
  return d;
}

py::dict fit_motor_joint(const std::string& joint, const std::vector<std::string>& fit_logs,
                         const std::vector<std::string>& validate_logs, const std::string& method,
                         bool one_stage, bool check_joint, bool screen,
                         const std::string& config_path, const py::object& progress) {
  const auto joint_id = models::parse_joint_id(joint);
  const auto chosen = parse_method(method);
  return fit_result_dict(run_interruptible<FitResult>(
      [&](ProgressQueue& q) {
        ident::MotorFitConfig config = ident::load_motor_fit_config(config_path);
        if (!screen) config.screening.enabled = false;
        ident::Provenance prov = python_provenance("fit_motor_joint");
        if (!config_path.empty()) prov.inputs.push_back(ident::hashed_input(config_path));
        q.push("fitting the " + joint + " on " + std::to_string(fit_logs.size()) + " log(s)");
        ident::MotorFitOutcome o = ident::run_joint_fit(
            {joint_id, fit_logs, validate_logs, one_stage, chosen, check_joint, config, prov});
        q.push("re-simulating the fit logs with the pack");
        auto v = ident::validate_pack("(fit)", o.pack, {fit_logs, {}, {}, false});
        return FitResult{std::move(o.pack), std::move(o.summary), std::move(v)};
      },
      progress));
}

py::dict fit_motor_arm(const std::string& shoulder_pack, const std::string& elbow_pack,
                       const std::vector<std::string>& fit_pairs,
                       const std::vector<std::string>& validate_pairs,
                       const std::string& angle_unit, bool check_pairs,
                       const std::string& config_path, const py::object& progress) {
  const auto unit = ident::parse_angle_unit_choice(angle_unit);
  return fit_result_dict(run_interruptible<FitResult>(
      [&](ProgressQueue& q) {
        const ident::MotorFitConfig config = ident::load_motor_fit_config(config_path);
        ident::Provenance prov = python_provenance("fit_motor_arm");
        if (!config_path.empty()) prov.inputs.push_back(ident::hashed_input(config_path));
        q.push("refitting the arm on " + std::to_string(fit_pairs.size()) + " pair(s)");
        ident::MotorFitOutcome o =
            ident::run_arm_refit({shoulder_pack, elbow_pack, fit_pairs, validate_pairs, unit,
                                  check_pairs, config, prov});
        q.push("re-simulating the fit pairs with the pack");
        auto v = ident::validate_pack("(fit)", o.pack, {{}, fit_pairs, {}, false});
        return FitResult{std::move(o.pack), std::move(o.summary), std::move(v)};
      },
      progress));
}

py::dict calibrate_muscles(const std::string& session, const std::string& model,
                           const std::string& method, std::uint64_t seed, int starts,
                           long evaluations, int particles, int generations, int polish_iterations,
                           int threads, const std::string& emg_mode, const std::string& config_path,
                           const std::string& out, const std::string& checkpoint, bool restart,
                           const std::vector<std::string>& prior, bool accept_poor,
                           const py::object& progress) {
  if (emg_mode != "causal" && emg_mode != "thesis")
    throw py::value_error("emg_mode: '" + emg_mode + "' is not one of causal, thesis");
  if (threads < 0 || starts < 0 || evaluations < 0 || particles < 0 || generations < 0 ||
      polish_iterations < 0)
    throw py::value_error(
        "starts, evaluations, particles, generations, polish_iterations and threads must not be "
        "negative");
  // Without `out` the pack goes to a private temporary folder, is read back and removed.
  fs::path tmp;
  std::string pack_path = out;
  if (out.empty()) {
    tmp = fs::temp_directory_path() / ("axo-calibration-" + std::to_string(std::random_device{}()) +
                                       "-" + std::to_string(seed));
    fs::create_directories(tmp);
    pack_path = (tmp / "muscle.pack.json").string();
  }
  struct Result {
    ident::SessionCalibrationOutcome outcome;
    nlohmann::json pack;
    std::vector<std::string> lines;
    ident::PackValidation on_all_exercises;
  };
  auto cleanup = [&] {
    std::error_code ec;
    if (!tmp.empty()) fs::remove_all(tmp, ec);
  };
  Result r;
  try {
    r = run_interruptible<Result>(
        [&](ProgressQueue& q) {
          ident::SessionCalibrationRequest req;
          req.session = session;
          req.model = model;
          req.method = method;
          req.overrides.seed = seed;
          req.overrides.starts = starts;
          req.overrides.evaluations = evaluations;
          req.overrides.generations = generations;
          if (particles > 0) req.overrides.particles = particles;
          if (polish_iterations > 0) req.overrides.polish_iterations = polish_iterations;
          req.overrides.threads =
              threads > 0 ? threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
          req.thesis_emg_mode = emg_mode == "thesis";
          req.config_path = config_path;
          req.prior_packs = prior;
          req.out = pack_path;
          req.checkpoint = checkpoint;
          req.restart = restart;
          // A pack returned, not written where the caller asked, carries its quality and is
          // always returned; one written to `out` follows the command line's rule.
          req.accept_poor = accept_poor || out.empty();
          req.quiet = true;  // the lines go to the callback, not to a terminal meter
          req.command = "axo.calibrate_muscles";
          Result res;
          std::vector<std::string> lines;
          res.outcome = ident::calibrate_session(req, [&](const std::string& line) {
            // A pack returned, not written: no line names the private temporary file.
            if (out.empty() && line.rfind("wrote ", 0) == 0) return;
            lines.push_back(line);
            q.push(line);
          });
          res.lines = lines;
          if (!res.outcome.interrupted && !res.outcome.poor_not_written) {
            res.pack = ident::read_pack_file(pack_path);
            res.on_all_exercises =
                ident::validate_pack(pack_path, res.pack, {{}, {}, {session}, true});
          }
          return res;
        },
        progress);
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  if (r.outcome.interrupted) {
    PyErr_SetString(PyExc_KeyboardInterrupt, r.outcome.interruption.c_str());
    throw py::error_already_set();
  }
  if (r.outcome.poor_not_written)
    throw py::value_error(r.outcome.verdict + " (out=" + out +
                          "; accept_poor=True writes it; the finished calibration is kept in its "
                          "checkpoint)");
  py::dict d;
  d["pack"] = to_python(r.pack);
  d["lines"] = r.lines;
  py::list recs;
  for (auto& rec : r.on_all_exercises.records) recs.append(record_dict(std::move(rec)));
  d["records"] = recs;
  return d;
}

py::list validate(const std::vector<std::string>& packs, const std::vector<std::string>& motor_logs,
                  const std::vector<std::string>& arm_pairs,
                  const std::vector<std::string>& sessions, bool all_exercises,
                  const py::object& progress) {
  auto results = run_interruptible<std::vector<ident::PackValidation>>(
      [&](ProgressQueue& q) {
        std::vector<nlohmann::json> read;
        for (const auto& p : packs) read.push_back(ident::read_pack_file(p));
        std::vector<ident::PackValidation> out;
        for (std::size_t k = 0; k < packs.size(); ++k) {
          q.push("scoring " + packs[k]);
          out.push_back(ident::validate_pack(packs[k], read[k],
                                             {motor_logs, arm_pairs, sessions, all_exercises}));
        }
        return out;
      },
      progress);
  py::list l;
  for (auto& v : results) l.append(validation_dict(std::move(v)));
  return l;
}

py::object load_pack(const std::string& path) { return to_python(ident::read_pack_file(path)); }

/// The pack with its checksum recomputed: for a pack edited in a notebook (a signature it carried
/// no longer verifies and is dropped, since it signed other content).
py::object seal_pack(const py::dict& pack) {
  nlohmann::json j = from_python(pack);
  j.erase("signature");
  return to_python(models::seal_pack(std::move(j)));
}

py::dict verify_pack(const std::string& path, const std::string& trusted_key_file) {
  const nlohmann::json pack = ident::read_pack_file(path);  // checksum, format, version, kind
  std::optional<models::PublicKey> trusted;
  if (!trusted_key_file.empty())
    trusted = models::public_key_from_json(
        ident::parse_json_text(trusted_key_file, ident::read_text_file(trusted_key_file)),
        trusted_key_file);
  py::dict d;
  d["path"] = path;
  d["kind"] = models::to_string(ident::pack_kind(pack));
  d["checksum"] = pack.value("checksum", "");
  d["checksum_ok"] = true;
  d["signature"] = models::to_string(models::pack_signature_status(pack, trusted));
  return d;
}

}  // namespace

void bind_fits(py::module_& m) {
  py::class_<Progress>(m, "Progress",
                       "One progress item: kind 'message' (a line the command prints; text) or "
                       "'progress' (a meter's update: phase, done, budget, units, status, "
                       "best_objective, rate_per_s, elapsed_s, remaining_s; text is the line a "
                       "terminal shows). str() gives the text.")
      .def_property_readonly("kind", [](const Progress& p) { return p.kind; })
      .def_property_readonly("text", [](const Progress& p) { return p.event.text; })
      .def_property_readonly("phase", [](const Progress& p) { return p.event.task; })
      .def_property_readonly("done", [](const Progress& p) { return p.event.done; })
      .def_property_readonly("budget", [](const Progress& p) { return p.event.budget; })
      .def_property_readonly("units", [](const Progress& p) { return p.event.units; })
      .def_property_readonly("status", [](const Progress& p) { return p.event.status; })
      .def_property_readonly("best_objective",
                             [](const Progress& p) { return p.event.best_objective; })
      .def_property_readonly("rate_per_s", [](const Progress& p) { return p.event.rate_per_s; })
      .def_property_readonly("elapsed_s", [](const Progress& p) { return p.event.elapsed_s; })
      .def_property_readonly("remaining_s", [](const Progress& p) { return p.event.remaining_s; })
      .def("__str__", [](const Progress& p) { return p.event.text; })
      .def("__repr__",
           [](const Progress& p) { return "<Progress " + p.kind + ": " + p.event.text + ">"; });
  m.def("fit_motor_joint", &fit_motor_joint, py::arg("joint"), py::arg("fit_logs"),
        py::arg("validate_logs") = std::vector<std::string>{}, py::arg("method") = "auto",
        py::arg("one_stage") = true, py::arg("check_joint") = true, py::arg("screen") = true,
        py::arg("config") = "", py::arg("progress") = py::none());
  m.def("fit_motor_arm", &fit_motor_arm, py::arg("shoulder_pack"), py::arg("elbow_pack"),
        py::arg("fit_pairs"), py::arg("validate_pairs") = std::vector<std::string>{},
        py::arg("angle_unit") = "detect", py::arg("check_pairs") = true, py::arg("config") = "",
        py::arg("progress") = py::none());
  m.def("calibrate_muscles", &calibrate_muscles, py::arg("session"), py::arg("model") = "2-muscle",
        py::arg("method") = "cmaes-lm", py::arg("seed") = 1, py::arg("starts") = 0,
        py::arg("evaluations") = 0, py::arg("particles") = 0, py::arg("generations") = 0,
        py::arg("polish_iterations") = 0, py::arg("threads") = 0, py::arg("emg_mode") = "causal",
        py::arg("config") = "", py::arg("out") = "", py::arg("checkpoint") = "",
        py::arg("restart") = false, py::arg("prior") = std::vector<std::string>{},
        py::arg("accept_poor") = false, py::arg("progress") = py::none());
  m.def("validate", &validate, py::arg("packs"), py::arg("motor_logs") = std::vector<std::string>{},
        py::arg("arm_pairs") = std::vector<std::string>{},
        py::arg("sessions") = std::vector<std::string>{}, py::arg("all_exercises") = false,
        py::arg("progress") = py::none());
  m.def("load_pack", &load_pack, py::arg("path"));
  m.def("seal_pack", &seal_pack, py::arg("pack"));
  m.def("verify_pack", &verify_pack, py::arg("path"), py::arg("trusted_key") = "");
}

}  // namespace axo::python
