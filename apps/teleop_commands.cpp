// `spacedyn reproduce` and `spacedyn teleop`.
#include "teleop_commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "eval.hpp"
#include "io/files.hpp"
#include "io/json_reader.hpp"
#include "model_loader.hpp"
#include "options.hpp"
#include "process.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "view.hpp"

namespace spacedyn::cli {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the paper's command: S = (-1/sqrt2, 0, -1/sqrt2, 0, 0, 0), l = 3
Command paper_command() {
  Command c;
  c.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0, 0.0;
  c.l = 3.0;
  return c;
}

Json number_or_null(double x) { return std::isnan(x) ? Json(nullptr) : Json(x); }

// keep at most ~max_rows samples evenly spaced in time, plus the last one
TeleopResult thin_out(const TeleopResult& r, int max_rows) {
  TeleopResult out;
  out.reason = r.reason;
  out.steps = r.steps;
  if (r.samples.empty()) return out;
  const double spacing = r.samples.back().t / max_rows;
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const bool final = i + 1 == r.samples.size();
    if (final || r.samples[i].t - last >= spacing) {
      out.samples.push_back(r.samples[i]);
      last = r.samples[i].t;
    }
  }
  return out;
}

// column numbers (1-based) of the trajectory CSV for gnuplot
struct Columns {
  int n;
  int t() const { return 1; }
  int dq(int i) const { return 1 + n + i; }
  int pe_x() const { return 2 + 2 * n; }
  int pe_z() const { return 4 + 2 * n; }
  int base_angle() const { return 5 + 2 * n; }
  int travel() const { return 11 + 2 * n; }
};

// The plot scripts name only files of the output directory, by relative names of the
// project's own choosing (gnuplot runs there): no user text is ever inside a script.
std::string gnuplot_scenario(const PaperScenario& s, const std::string& png, int n) {
  const Columns c{n};
  const std::string csv = s.name + ".csv";
  std::ostringstream g;
  g << "set terminal pngcairo size 1400,560 font ',11'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 1,2 title '" << s.title << "'\n"
    << "set grid\nset xlabel 'time [s]'\nset ylabel 'joint velocity [rad/s]'\n"
    << "set key outside right\n"
    << "plot for [i=1:" << n << "] '" << csv << "' using " << c.t() << ":(column(" << c.dq(0)
    << "+i)) every ::1 with lines lw 1.5 title sprintf('dq%d', i)\n"
    << "set xlabel 'x [m]'\nset ylabel 'z [m]'\nset size ratio -1\nunset key\n"
    << "plot '" << csv << "' using " << c.pe_x() << ":" << c.pe_z()
    << " every ::1 with lines lw 2 lc rgb '#0060ad'\n"
    << "unset multiplot\n";
  return g.str();
}

std::string gnuplot_fig6(const std::string& png, int n) {
  const Columns c{n};
  auto csv = [&](const char* name) { return std::string(name) + ".csv"; };
  std::ostringstream g;
  g << "set terminal pngcairo size 1400,560 font ',11'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 1,2 title 'Fig. 6: base attitude reaction'\n"
    << "set grid\nset xlabel 'end-point travel [m]'\nset ylabel 'base attitude [rad]'\n"
    << "set key top left\n";
  const char* pairs[2][3] = {{"(a) configuration 1", "fig2_sc_pinv", "fig3_sc_nsm_q1"},
                             {"(b) configuration 2", "fig5_sc_pinv_q2", "fig4_sc_nsm_q2"}};
  for (const auto& p : pairs)
    g << "set title '" << p[0] << "'\n"
      << "plot '" << csv(p[1]) << "' using " << c.travel() << ":" << c.base_angle()
      << " every ::1 with lines lw 2 title 'SC pseudoinverse', '" << csv(p[2]) << "' using "
      << c.travel() << ":" << c.base_angle()
      << " every ::1 with lines lw 2 dt 2 title 'SC null space'\n";
  g << "unset multiplot\n";
  return g.str();
}

// Writes DIR/NAME.gp and runs gnuplot on it in DIR (an argv, no shell); the plot goes to a
// temporary that replaces DIR/NAME.png only when gnuplot succeeds. False if the plot failed
// (then no DIR/NAME.png is left, not even one of an earlier run).
bool plot(const fs::path& dir, const std::string& name,
          const std::function<std::string(const std::string& png)>& script) {
  const std::string png = name + ".png";
  const std::string partial = "." + png + ".partial";
  io::write_file((dir / (name + ".gp")).string(), script(png));
  // the committed script names NAME.png; gnuplot is given the same script writing the partial
  io::write_file((dir / ("." + name + ".gp.partial")).string(), script(partial));
  const bool ok = run_program({"gnuplot", "." + name + ".gp.partial"}, dir.string()) == 0;
  std::error_code ec;
  fs::remove(dir / ("." + name + ".gp.partial"), ec);
  if (ok && fs::is_regular_file(dir / partial, ec)) {
    fs::rename(dir / partial, dir / png, ec);
    if (!ec) return true;
  }
  fs::remove(dir / partial, ec);
  fs::remove(dir / png, ec);
  return false;
}

std::string fmt(double x, int precision = 4) {
  if (std::isnan(x)) return "-";
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

// --- option parsing for `spacedyn teleop` -------------------------------------

ControlLaw parse_law(const std::string& name, const std::string& v) {
  ControlLaw law{};
  if (!law_from_name(v, law))
    throw InputError(name + ": " + quoted(v) + " is not one of " + law_names());
  return law;
}

// One teleop setting: its value (a string from the command line, any JSON value from a
// scenario file) and its name in messages ("--l", or "FILE: l").
struct Setting {
  Json value;
  std::string name;
};

// A finite number: a JSON number, or text that is one.
double setting_real(const Setting& s) {
  if (s.value.is_string())
    return parse_real(s.name, s.value.get<std::string>(), -HUGE_VAL, HUGE_VAL);
  if (!s.value.is_number())
    throw InputError(s.name + ": expected a number, got " + s.value.dump().substr(0, 60));
  const double x = s.value.get<double>();
  if (!std::isfinite(x)) throw InputError(s.name + ": not a finite number");
  return x;
}

// An integer in [min, max]: a JSON integer, or text that is one (no fraction, no exponent).
long long setting_integer(const Setting& s, long long min, long long max) {
  return parse_integer(s.name, s.value.is_string() ? s.value.get<std::string>() : s.value.dump(),
                       min, max);
}

std::vector<double> setting_list(const Setting& s) {
  if (s.value.is_string()) return parse_real_list(s.name, s.value.get<std::string>());
  if (!s.value.is_array()) throw InputError(s.name + ": expected a list of numbers");
  std::vector<double> out;
  for (const Json& e : s.value) out.push_back(setting_real({e, s.name}));
  return out;
}

std::string setting_string(const Setting& s) {
  if (!s.value.is_string()) throw InputError(s.name + ": expected a string");
  return s.value.get<std::string>();
}

}  // namespace

std::vector<PaperScenario> paper_scenarios() {
  TeleopOptions base;
  base.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws (d_ref = 0)
  base.command = paper_command();
  base.controller.epsilon = 0.01;
  base.dt = 1e-3;
  base.max_joint_step = 1e-3;
  base.blowup_joint_speed = 100.0;
  auto make = [&](std::string name, std::string title, ControlLaw law, int config, double t_max) {
    PaperScenario s{std::move(name), std::move(title), law, config, base};
    s.options.controller.law = law;
    s.options.t_max = t_max;
    return s;
  };
  // pseudoinverse and DLS move the end point at l = 3 m/s; SC laws at l det(J J')
  return {make("fig1_pinv", "Fig. 1: conventional pseudoinverse, configuration 1",
               ControlLaw::Pseudoinverse, 1, 1.0),
          make("fig2_sc_pinv", "Fig. 2: SC pseudoinverse, configuration 1",
               ControlLaw::ScPseudoinverse, 1, 30.0),
          make("fig3_sc_nsm_q1", "Fig. 3: SC null-space minimisation, configuration 1",
               ControlLaw::ScNullSpace, 1, 30.0),
          make("fig4_sc_nsm_q2", "Fig. 4: SC null-space minimisation, configuration 2",
               ControlLaw::ScNullSpace, 2, 30.0),
          make("fig5_sc_pinv_q2", "Fig. 5: SC pseudoinverse, configuration 2",
               ControlLaw::ScPseudoinverse, 2, 30.0),
          make("dls_q1", "Damped least squares, configuration 1", ControlLaw::DampedLeastSquares, 1,
               1.0)};
}

double base_angle_at_travel(const TeleopResult& r, double travel) {
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const TeleopSample& a = r.samples[i - 1];
    const TeleopSample& b = r.samples[i];
    if (a.travel <= travel && b.travel >= travel && b.travel > a.travel) {
      const double w = (travel - a.travel) / (b.travel - a.travel);
      return a.base_angle + w * (b.base_angle - a.base_angle);
    }
  }
  return kNaN;
}

OrderedJson scenario_metrics(const TeleopResult& r) {
  OrderedJson m;
  const TeleopSample& first = r.samples.front();
  const TeleopSample& last = r.samples.back();
  // extremes along the trajectory
  double qd_max = 0.0, t_qd_max = 0.0, dev = 0.0, ori = 0.0, cTc_min = kNaN, t_cTc_min = kNaN;
  double mom = 0.0;
  for (const TeleopSample& s : r.samples) {
    const double v = s.qd.norm();
    if (v > qd_max) qd_max = v, t_qd_max = s.t;
    dev = std::max(dev, s.path_deviation);
    ori = std::max(ori, s.orientation_error);
    mom = std::max(mom, s.momentum_error);
    if (!std::isnan(s.cTc) && (std::isnan(cTc_min) || s.cTc < cTc_min))
      cTc_min = s.cTc, t_cTc_min = s.t;
  }
  m["stop_reason"] = to_string(r.reason);
  m["steps"] = r.steps;
  m["t_final"] = last.t;
  m["qd_norm_initial"] = first.qd.norm();
  m["qd_norm_max"] = qd_max;
  m["t_qd_norm_max"] = t_qd_max;
  m["qd_norm_final"] = last.qd.norm();
  if (r.reason == StopReason::BlowUp)
    m["blow_up"] = {{"t", last.t}, {"travel", last.travel}, {"sigma_min", last.sigma_min}};
  else
    m["blow_up"] = nullptr;
  m["travel_final"] = last.travel;
  m["path_deviation_max"] = dev;
  m["orientation_drift_max"] = ori;
  m["base_angle_final"] = last.base_angle;
  m["sigma_min_final"] = last.sigma_min;
  m["det_JJt_initial"] = first.det_JJt;
  m["det_JJt_final"] = last.det_JJt;
  m["cTc_min"] = number_or_null(cTc_min);
  m["t_cTc_min"] = number_or_null(t_cTc_min);
  m["momentum_error_max"] = mom;
  OrderedJson at = OrderedJson::array();
  for (double s = 0.05; s <= last.travel + 1e-12; s += 0.05)
    at.push_back({s, base_angle_at_travel(r, s)});
  m["base_angle_at_travel"] = at;
  return m;
}

std::string reproduce_usage() {
  return "usage: spacedyn reproduce --out DIR [--no-plots]\n"
         "  Runs the paper's six teleoperation scenarios on the built-in rrc7 and writes\n"
         "  DIR/<scenario>.csv, DIR/<scenario>.png, DIR/fig6_base_attitude.png,\n"
         "  DIR/summary.json, DIR/summary.md and DIR/index.html (every scenario in 3-D,\n"
         "  as spacedyn view draws it, Fig. 6's pairs side by side). Plots need gnuplot.\n";
}

int run_reproduce(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string dir_arg;
  bool plots = true;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      out << reproduce_usage();
      return 0;
    } else if (args[i] == "--out" && i + 1 < args.size()) {
      dir_arg = args[++i];
    } else if (args[i] == "--no-plots") {
      plots = false;
    } else {
      err << "spacedyn reproduce: error: unexpected argument " << quoted(args[i])
          << " (usage: spacedyn reproduce --out DIR [--no-plots])\n";
      return 2;
    }
  }
  if (dir_arg.empty()) {
    err << "spacedyn reproduce: error: --out DIR is required (usage: spacedyn reproduce --out "
           "DIR [--no-plots])\n";
    return 2;
  }
  try {
    const fs::path dir(dir_arg);
    fs::create_directories(dir);
    const Model model(rrc7_parameters());
    const auto scenarios = paper_scenarios();
    std::map<std::string, TeleopResult> results;
    OrderedJson summary;
    summary["model"] = "rrc7";
    const Command command = paper_command();
    summary["command"] = {{"S", std::vector<double>(command.S.data(), command.S.data() + 6)},
                          {"l", command.l}};
    summary["epsilon"] = 0.01;
    std::vector<nlohmann::ordered_json> view_runs;
    // run every scenario, reporting progress
    int index = 0;
    for (const PaperScenario& s : scenarios) {
      ++index;
      State initial(model);
      initial.q = s.configuration == 1 ? rrc7_q_init1() : rrc7_q_init2();
      err << "[" << index << "/" << scenarios.size() << "] " << s.name << ": " << s.title << "\n";
      double next_report = 0.1;
      const TeleopResult r = run_teleop(model, s.options, initial, [&](const TeleopSample& x) {
        if (x.t >= next_report * s.options.t_max) {
          err << "  t = " << fmt(x.t) << " s, travel = " << fmt(x.travel)
              << " m, |qd| = " << fmt(x.qd.norm()) << " rad/s\n";
          next_report += 0.1;
        }
      });
      err << "  done: " << to_string(r.reason) << " after " << r.steps << " steps\n";
      io::OutputFile csv((dir / (s.name + ".csv")).string());
      const TeleopResult kept = thin_out(r, 3000);
      write_trajectory_csv(kept, csv.stream());
      csv.commit();
      // the page's run: at most 600 of the CSV's rows
      view_runs.push_back(view_run(model, s.options.controller.endpoint, s.name, s.title,
                                   thin_out(kept, 600).samples, command.S.head<3>().normalized()));
      OrderedJson m;
      m["title"] = s.title;
      m["configuration"] = s.configuration;
      OrderedJson metrics = scenario_metrics(r);
      m.update(metrics);
      summary["scenarios"][s.name] = m;
      results.emplace(s.name, r);
    }
    // Fig. 6: base attitude of SC pseudoinverse vs SC null space at equal travel
    const char* pairs[2][3] = {{"a", "fig2_sc_pinv", "fig3_sc_nsm_q1"},
                               {"b", "fig5_sc_pinv_q2", "fig4_sc_nsm_q2"}};
    for (const auto& p : pairs) {
      const TeleopResult& pinv = results.at(p[1]);
      const TeleopResult& nsm = results.at(p[2]);
      const double travel = std::min(pinv.samples.back().travel, nsm.samples.back().travel);
      const double a_pinv = base_angle_at_travel(pinv, travel);
      const double a_nsm = base_angle_at_travel(nsm, travel);
      summary["fig6"][p[0]] = {{"sc_pinv", p[1]},
                               {"sc_nsm", p[2]},
                               {"travel", travel},
                               {"base_angle_sc_pinv", number_or_null(a_pinv)},
                               {"base_angle_sc_nsm", number_or_null(a_nsm)},
                               {"reduction", number_or_null(1.0 - a_nsm / a_pinv)}};
    }
    io::write_file((dir / "summary.json").string(), format_json(summary));
    // summary.md: one row per scenario
    std::ostringstream md;
    md << "# Paper reproduction summary (rrc7, S = (-1/sqrt2, 0, -1/sqrt2, 0, 0, 0), l = 3, "
          "epsilon = 0.01)\n\n"
       << "| scenario | stop | t_final [s] | |qd| initial / max / final [rad/s] | blow-up t, "
          "travel | travel [m] | max path dev. [m] | max orient. drift [rad] | base angle "
          "final [rad] | min c'c |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const PaperScenario& s : scenarios) {
      const OrderedJson& m = summary["scenarios"][s.name];
      md << "| " << s.name << " | " << m["stop_reason"].get<std::string>() << " | "
         << fmt(m["t_final"]) << " | " << fmt(m["qd_norm_initial"]) << " / "
         << fmt(m["qd_norm_max"]) << " / " << fmt(m["qd_norm_final"]) << " | ";
      if (m["blow_up"].is_null())
        md << "- | ";
      else
        md << fmt(m["blow_up"]["t"]) << " s, " << fmt(m["blow_up"]["travel"]) << " m | ";
      md << fmt(m["travel_final"]) << " | " << fmt(m["path_deviation_max"], 3) << " | "
         << fmt(m["orientation_drift_max"], 3) << " | " << fmt(m["base_angle_final"]) << " | "
         << (m["cTc_min"].is_null() ? std::string("-") : fmt(m["cTc_min"])) << " |\n";
    }
    md << "\n## Fig. 6: base attitude at equal travel\n\n"
       << "| pair | travel [m] | SC pseudoinverse [rad] | SC null space [rad] | reduction |\n"
       << "|---|---|---|---|---|\n";
    for (const auto& p : pairs) {
      const OrderedJson& f = summary["fig6"][p[0]];
      md << "| (" << p[0] << ") " << p[1] << " vs " << p[2] << " | " << fmt(f["travel"]) << " | "
         << fmt(f["base_angle_sc_pinv"]) << " | " << fmt(f["base_angle_sc_nsm"]) << " | "
         << (f["reduction"].is_null() ? std::string("-")
                                      : fmt(100.0 * f["reduction"].get<double>(), 3) + " %")
         << " |\n";
    }
    io::write_file((dir / "summary.md").string(), md.str());
    // index.html: every scenario in one page, the pairs of Fig. 6 side by side
    std::vector<std::vector<std::string>> view_pairs;
    for (const auto& p : pairs) view_pairs.push_back({p[1], p[2]});
    io::write_file((dir / "index.html").string(),
                   view_page(view_document(view_runs, view_pairs), "spacedyn reproduce"));
    // plots; without them, the plots and scripts of an earlier run are removed
    const int n = model.num_q();
    std::vector<std::string> plot_names;
    for (const PaperScenario& s : scenarios) plot_names.push_back(s.name);
    plot_names.push_back("fig6_base_attitude");
    if (!plots) {
      for (const std::string& name : plot_names) {
        std::error_code ec;
        fs::remove(dir / (name + ".png"), ec);
        fs::remove(dir / (name + ".gp"), ec);
      }
    } else {
      bool ok = true;
      for (const PaperScenario& s : scenarios)
        ok = plot(dir, s.name,
                  [&](const std::string& png) { return gnuplot_scenario(s, png, n); }) &&
             ok;
      ok = plot(dir, "fig6_base_attitude",
                [&](const std::string& png) { return gnuplot_fig6(png, n); }) &&
           ok;
      if (!ok) {
        err << "spacedyn reproduce: error: gnuplot failed or is not installed; CSV and summary "
               "files are written, plots are not\n";
        return 1;
      }
    }
    out << "wrote " << scenarios.size() << " scenarios to " << dir.string() << "\n";
    return 0;
  } catch (const OutputError& e) {
    err << "spacedyn reproduce: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "spacedyn reproduce: error: " << e.what() << "\n";
    return 2;
  }
}

std::string teleop_usage() {
  return "usage: spacedyn teleop [--scenario FILE.json] [--model MODEL] [--law LAW]\n"
         "         [--inertia warn|repair|strict] [--strict]\n"
         "         [--config 1|2 | --q q1,...,qn] [--S s1,...,s6] [--l L] [--epsilon E]\n"
         "         [--sigma-rule clamped|literal] [--null-vector unit|cofactor]\n"
         "         [--d-ref initial|D] [--task x,y,z,rx,ry,rz] [--max-joint-rate W]\n"
         "         [--rate-limits model|none] [--dls-threshold S] [--dls-lambda L]\n"
         "         [--end-point NAME] [--endpoint K] [--hold NAME[,NAME...]]\n"
         "         [--stack NAME=s1,...,s6]\n"
         "         [--mode kinematic|dynamic]\n"
         "         [--dt DT] [--max-joint-step H] [--t-max T] [--max-travel X] [--blowup W]\n"
         "         [--servo-gain K] [--out FILE.csv]\n"
         "  Simulates one teleoperation run and writes its trajectory CSV (stdout without\n"
         "  --out). LAW: pinv, nsm, sc_pinv (default), sc_nsm, dls, sc_adj (n = task size).\n"
         "  --task: the commanded end-point directions (default all six; S keeps six\n"
         "  entries, the others are ignored). --d-ref initial (default): the SC laws' d_ref\n"
         "  is their det at the start, so the end point starts at l m/s; a number D fixes it\n"
         "  (0: the paper's unscaled laws). --max-joint-rate W [rad/s or m/s] and the\n"
         "  model's velocity limits (--rate-limits model, default) scale the rates down.\n"
         "  MODEL: rrc7 (default),\n"
         "  a .urdf file or a JSON model file. --inertia warn|repair|strict (--strict:\n"
         "  strict): what loading does with a non-physical inertia (default warn: a warning\n"
         "  on stderr). --end-point NAME: the model's end points replaced by one at the\n"
         "  frame or link NAME (a URDF link), which --endpoint K then counts.\n"
         "  --hold NAMES: up to 3 more end points held still through the base (a stacked\n"
         "  task under the same --task, at most 12 rows in all): end points of the model,\n"
         "  or with --end-point any frames or links. --stack NAME=S: one more end point\n"
         "  commanded along its own unit screw S at the same l. The last line then gives\n"
         "  the stacked end points' largest distance from their lines, stacked_deviation\n"
         "  [m].\n"
         "  A scenario file holds the same keys without the dashes\n"
         "  (e.g. {\"law\": \"sc_nsm\", \"config\": 1, \"t_max\": 5}); options override it.\n"
         "  Defaults: the paper's S = (-1/sqrt2, 0, -1/sqrt2, 0, 0, 0), l = 0.1,\n"
         "  epsilon = 0.01, dt = 1e-3 s, max-joint-step = 1e-3 rad, t-max = 10 s,\n"
         "  blowup = 100 rad/s; the paper's runs add --d-ref 0 --l 3 (spacedyn reproduce).\n";
}

namespace {

// The keys of a scenario file (the options without their dashes, '-' as '_').
const std::set<std::string> kTeleopKeys = {"model",
                                           "inertia",
                                           "law",
                                           "config",
                                           "q",
                                           "S",
                                           "l",
                                           "epsilon",
                                           "sigma_rule",
                                           "null_vector",
                                           "d_ref",
                                           "task",
                                           "rate_limits",
                                           "max_joint_rate",
                                           "dls_threshold",
                                           "dls_lambda",
                                           "endpoint",
                                           "end_point",
                                           "hold",
                                           "stack",
                                           "mode",
                                           "dt",
                                           "max_joint_step",
                                           "t_max",
                                           "max_travel",
                                           "blowup",
                                           "servo_gain"};

// Adds a scenario's keys to `settings` (those already set, by options, win).
void add_scenario(const Json& file, const std::string& source,
                  std::map<std::string, Setting>& settings) {
  if (!file.is_object()) throw InputError(source + ": a scenario file holds one JSON object");
  for (const auto& [key, value] : file.items()) {
    if (json::is_comment_key(key)) continue;
    if (kTeleopKeys.count(key) == 0)
      throw InputError(source + ": unknown key " + quoted(key) + " (see spacedyn teleop --help)");
    settings.emplace(key, Setting{value, source + ": " + key});
  }
}

// A comma list of names (--hold), none empty.
std::vector<std::string> split_names(const Setting& v) {
  const std::string text = setting_string(v);
  std::vector<std::string> names;
  for (std::size_t begin = 0;;) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    names.push_back(text.substr(begin, end - begin));
    if (names.back().empty())
      throw InputError(v.name + ": " + quoted(text) + ": an empty name (a comma list of names)");
    if (end == text.size()) return names;
    begin = end + 1;
  }
}

TeleopSetup setup_from(const std::map<std::string, Setting>& settings) {
  const auto model_it = settings.find("model");
  const std::string model_spec =
      model_it != settings.end() ? setting_string(model_it->second) : "rrc7";
  TeleopSetup setup;
  UrdfOptions model_options;
  if (const auto it = settings.find("inertia"); it != settings.end()) {
    try {
      model_options.inertia = parse_inertia_policy(it->second.name, setting_string(it->second));
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  std::string end_point;
  if (const auto it = settings.find("end_point"); it != settings.end()) {
    end_point = setting_string(it->second);
    if (end_point.empty()) throw InputError(it->second.name + ": empty (a frame or link name)");
    model_options.end_points.push_back(end_point);
  }
  // --hold: end points held still, stacked with the commanded one (with --end-point, any
  // frames or links, made end points beside it; else end points of the model)
  std::vector<std::string> held;
  const auto hold_it = settings.find("hold");
  if (hold_it != settings.end()) {
    held = split_names(hold_it->second);
    if (!end_point.empty())
      model_options.end_points.insert(model_options.end_points.end(), held.begin(), held.end());
  }
  // --stack NAME=S: one more end point commanded along its own screw S (the same kinds of name)
  std::string stacked_name;
  Vector6d stacked_S = Vector6d::Zero();
  const auto stack_it = settings.find("stack");
  if (stack_it != settings.end()) {
    const std::string text = setting_string(stack_it->second);
    const std::size_t eq = text.rfind('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(stack_it->second.name + ": " + quoted(text) +
                       ": must be NAME=s1,s2,s3,s4,s5,s6 (an end point and its unit screw)");
    stacked_name = text.substr(0, eq);
    const auto S = setting_list({Json(text.substr(eq + 1)), stack_it->second.name});
    if (S.size() != 6 || std::abs(Eigen::Map<const Vector6d>(S.data()).norm() - 1.0) > 1e-9)
      throw InputError(stack_it->second.name + ": " + quoted(text.substr(eq + 1)) +
                       ": the screw must have 6 values of norm 1 (to 1e-9)");
    stacked_S = Eigen::Map<const Vector6d>(S.data());
    if (!end_point.empty()) model_options.end_points.push_back(stacked_name);
  }
  UrdfImport loaded = load_any_model(model_spec, model_options);
  const auto end_point_index = [&](const std::string& name, const Setting& v) {
    const auto at = std::find(loaded.end_points.begin(), loaded.end_points.end(), name);
    if (at != loaded.end_points.end()) return static_cast<int>(at - loaded.end_points.begin());
    std::string list;
    for (const std::string& e : loaded.end_points) list += (list.empty() ? "" : ", ") + quoted(e);
    throw InputError(v.name + ": " + quoted(name) + " is not an end point of the model (" +
                     (list.empty() ? std::string("it has none") : "its end points: " + list) +
                     "; with --end-point, any frame or link)");
  };
  setup.warnings = std::move(loaded.warnings);
  setup.model = std::make_shared<const Model>(std::move(loaded.parameters));
  const Model& model = *setup.model;
  TeleopOptions& o = setup.options;
  o.command = paper_command();
  o.command.l = 0.1;  // m/s at the start (SpeedScale::Initial); the paper's runs: d_ref 0, l 3
  o.max_joint_step = 1e-3;
  o.blowup_joint_speed = 100.0;
  if (!end_point.empty())
    o.controller.endpoint = end_point_index(end_point, settings.at("end_point"));
  State& initial = setup.initial;
  initial = State(model);
  if (model_spec == "rrc7") initial.q = rrc7_q_init1();
  const auto choose = [](const Setting& v, std::initializer_list<const char*> names) {
    const std::string r = setting_string(v);
    int k = 0;
    for (const char* name : names) {
      if (r == name) return k;
      ++k;
    }
    std::string list;
    for (const char* name : names) list += (list.empty() ? "" : " or ") + std::string(name);
    throw InputError(v.name + ": " + quoted(r) + " is not " + list);
  };
  for (const auto& [key, v] : settings) {
    if (key == "model" || key == "inertia" || key == "end_point" || key == "hold" ||
        key == "stack") {
      continue;
    } else if (key == "law") {
      o.controller.law = parse_law(v.name, setting_string(v));
    } else if (key == "config") {
      if (model_spec != "rrc7") throw InputError(v.name + ": only for the built-in rrc7 (use q)");
      initial.q = setting_integer(v, 1, 2) == 1 ? rrc7_q_init1() : rrc7_q_init2();
    } else if (key == "q") {
      const auto q = setting_list(v);
      if (static_cast<int>(q.size()) != model.num_q())
        throw InputError(v.name + ": has " + std::to_string(q.size()) + " values, model has " +
                         std::to_string(model.num_q()) + " joints");
      initial.q = Eigen::Map<const Eigen::VectorXd>(q.data(), model.num_q());
    } else if (key == "S") {
      const auto S = setting_list(v);
      if (S.size() != 6)
        throw InputError(v.name + ": needs 6 values, got " + std::to_string(S.size()));
      o.command.S = Eigen::Map<const Vector6d>(S.data());
      if (std::abs(o.command.S.norm() - 1.0) > 1e-9)
        throw InputError(v.name + ": must be a unit screw (norm 1 to 1e-9)");
    } else if (key == "l") {
      o.command.l = setting_real(v);
      if (!(o.command.l >= 0.0)) throw InputError(v.name + ": must be >= 0");
    } else if (key == "epsilon") {
      o.controller.epsilon = setting_real(v);
    } else if (key == "sigma_rule") {
      o.controller.sigma_rule =
          choose(v, {"clamped", "literal"}) == 0 ? SigmaRule::InverseClamped : SigmaRule::Literal;
    } else if (key == "null_vector") {
      o.controller.null_vector = choose(v, {"unit", "cofactor"}) == 0
                                     ? NullVectorRule::UnitContinuous
                                     : NullVectorRule::Cofactor;
    } else if (key == "d_ref") {
      if (v.value.is_string() && v.value.get<std::string>() == "initial") {
        o.speed_scale = SpeedScale::Initial;
      } else {
        o.speed_scale = SpeedScale::Given;
        o.controller.d_ref = setting_real(v);
      }
    } else if (key == "task") {
      try {
        o.controller.task = task_from_directions(setting_string(v));
      } catch (const InputError& e) {
        throw InputError(v.name + ": " + e.what());
      }
    } else if (key == "rate_limits") {
      o.controller.model_rate_limits = choose(v, {"model", "none"}) == 0;
    } else if (key == "max_joint_rate") {
      o.controller.max_joint_rate = setting_real(v);
    } else if (key == "dls_threshold") {
      o.controller.dls_sigma_threshold = setting_real(v);
    } else if (key == "dls_lambda") {
      o.controller.dls_lambda_max = setting_real(v);
    } else if (key == "endpoint") {
      o.controller.endpoint = static_cast<int>(setting_integer(v, 0, model.num_endpoints() - 1));
    } else if (key == "mode") {
      o.mode =
          choose(v, {"kinematic", "dynamic"}) == 0 ? TeleopMode::Kinematic : TeleopMode::Dynamic;
    } else if (key == "dt") {
      o.dt = setting_real(v);
    } else if (key == "max_joint_step") {
      o.max_joint_step = setting_real(v);
    } else if (key == "t_max") {
      o.t_max = setting_real(v);
    } else if (key == "max_travel") {
      o.max_travel = setting_real(v);
    } else if (key == "blowup") {
      o.blowup_joint_speed = setting_real(v);
    } else if (key == "servo_gain") {
      o.servo_gain = setting_real(v);
    } else {
      throw InputError("unknown option " + quoted("--" + key) + " (see spacedyn teleop --help)");
    }
  }
  // the stacked end points, each under the commanded end point's task: --stack's first (its
  // screw), then the held ones (screw zero)
  if (!stacked_name.empty()) {
    StackedEndpoint& e = o.controller.stacked[static_cast<std::size_t>(o.controller.num_stacked)];
    e.endpoint = end_point_index(stacked_name, stack_it->second);
    e.task = o.controller.task;
    o.command.S_stacked[static_cast<std::size_t>(o.controller.num_stacked++)] = stacked_S;
  }
  if (held.size() + static_cast<std::size_t>(o.controller.num_stacked) >
      static_cast<std::size_t>(kMaxStackedEndpoints))
    throw InputError(hold_it->second.name + ": " + std::to_string(held.size()) +
                     " end points, at most " +
                     std::to_string(kMaxStackedEndpoints - o.controller.num_stacked));
  for (const std::string& name : held) {
    StackedEndpoint& e = o.controller.stacked[static_cast<std::size_t>(o.controller.num_stacked++)];
    e.endpoint = end_point_index(name, hold_it->second);
    e.task = o.controller.task;
  }
  return setup;
}

}  // namespace

TeleopSetup teleop_setup(const std::vector<std::string>& args, std::string* out_path) {
  // options first, then scenario files (options win over a file's keys)
  std::map<std::string, Setting> settings;
  std::vector<std::string> scenarios;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0)
      throw InputError("unexpected argument " + quoted(a) + " (see spacedyn teleop --help)");
    if (a == "--strict") {  // the one option without a value: --inertia strict
      if (!settings.emplace("inertia", Setting{"strict", a}).second)
        throw InputError("option '--strict' given with --inertia or twice");
      continue;
    }
    if (i + 1 >= args.size()) throw InputError("option " + quoted(a) + " needs a value");
    std::string key = a.substr(2);
    for (char& ch : key)
      if (ch == '-') ch = '_';
    const std::string& value = args[++i];
    if (key == "scenario") {
      scenarios.push_back(value);
    } else if (key == "out") {
      if (out_path == nullptr) throw InputError("--out is not accepted here");
      *out_path = value;
    } else {
      if (kTeleopKeys.count(key) == 0)
        throw InputError("unknown option " + quoted(a) + " (see spacedyn teleop --help)");
      if (!settings.emplace(key, Setting{value, a}).second)
        throw InputError("option " + quoted(a) + " given twice");
    }
  }
  for (const std::string& path : scenarios) add_scenario(read_json_file(path), path, settings);
  return setup_from(settings);
}

TeleopSetup teleop_setup_from_scenario(const std::string& text, const std::string& source) {
  std::map<std::string, Setting> settings;
  add_scenario(json::parse_strict<InputError>(text, source), source, settings);
  return setup_from(settings);
}

int run_teleop_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      out << teleop_usage();
      return 0;
    }
  }
  try {
    std::string out_path;
    const TeleopSetup setup = teleop_setup(args, &out_path);
    for (const InertiaWarning& w : setup.warnings)
      err << "spacedyn teleop: warning: " << w.text() << "\n";
    const Model& model = *setup.model;
    const TeleopOptions& o = setup.options;
    const State& initial = setup.initial;
    // run, streaming the rows (O(1) memory); a regular file replaces OUT only when complete.
    // Every sample is finite: TeleopSimulation refuses a step that is not (StopReason::NonFinite).
    std::unique_ptr<io::OutputFile> file;
    if (!out_path.empty()) file = std::make_unique<io::OutputFile>(out_path);
    std::ostream& csv = file ? file->stream() : out;
    TeleopSimulation sim(model, o, initial);
    if (o.command.l > 0.0 && std::abs(sim.sample().speed_ratio) < 1e-3)
      err << "spacedyn teleop: warning: the end point starts at " << sim.sample().speed_ratio
          << " of the commanded speed l (" << law_name(o.controller.law)
          << ", d_ref = " << sim.options().controller.d_ref
          << "): the run barely moves (a singular start, --d-ref too large, or the joint-rate "
             "limits)\n";
    write_trajectory_csv_header(model.num_q(), csv);
    write_trajectory_csv_row(sim.sample(), csv);
    StopReason reason = StopReason::None;
    long long steps = 0;
    double stacked_deviation = 0.0;
    while (reason == StopReason::None) {
      reason = sim.step();
      ++steps;
      stacked_deviation = std::max(stacked_deviation, sim.sample().stacked_deviation);
      if (reason == StopReason::NonFinite) {
        std::ostringstream what;
        what << "the simulation left the finite numbers after t = " << sim.sample().t << " s (step "
             << steps << "); no row written for it";
        throw InputError(what.str());
      }
      if (steps % o.record_every == 0 || reason != StopReason::None)
        write_trajectory_csv_row(sim.sample(), csv);
      if (!csv) break;  // the write error is reported below
    }
    if (file) {
      file->commit();
    } else {
      csv.flush();
      if (!csv) throw OutputError("cannot write the trajectory to standard output");
    }
    const TeleopSample& last = sim.sample();
    err << "spacedyn teleop: stop=" << to_string(reason) << " t=" << last.t
        << " travel=" << last.travel << " steps=" << steps;
    if (o.controller.num_stacked > 0) err << " stacked_deviation=" << stacked_deviation;
    err << "\n";
    return 0;
  } catch (const OutputError& e) {
    err << "spacedyn teleop: error: " << json::one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& ch : what)
      if (ch == '\n') ch = ' ';
    err << "spacedyn teleop: error: " << what << "\n";
    return 2;
  }
}

}  // namespace spacedyn::cli
