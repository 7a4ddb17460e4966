// `spacedyn SUBCOMMAND ...`: the one place subcommands are registered.
#include "cli.hpp"

#include <ostream>

#include "convert.hpp"
#include "eval.hpp"
#include "info.hpp"
#include "model_loader.hpp"
#include "options.hpp"
#include "rt.hpp"
#include "spacedyn/version.hpp"
#include "teleop_commands.hpp"
#include "view.hpp"

namespace spacedyn::cli {

std::string eval_usage() {
  return "usage: spacedyn eval FILE.json [--model MODEL] [--inertia warn|repair|strict]\n"
         "         [--strict]\n"
         "  Evaluates every case of FILE.json (SpaceDyn reference format: top-level\n"
         "  gravity, model and cases[] with name and input) and prints\n"
         "  {\"cases\": [{\"name\", \"output\"}]} as JSON: AA, RR, vv, ww, vd, wd, HH,\n"
         "  endpoints, r_ne_bias, r_ne, f_dyn, rk4_10_steps.\n"
         "  --model MODEL  use MODEL instead of the file's model: \"rrc7\" (built in),\n"
         "                 a .urdf file or a JSON model file; the file's gravity is kept.\n" +
         inertia_usage() + "  Warnings go to standard error, one line each.\n";
}

std::string usage() {
  return "usage: spacedyn COMMAND [options]      (spacedyn COMMAND --help for details)\n"
         "       spacedyn --help | -h               this text\n"
         "       spacedyn --version | -V            prints \"spacedyn X.Y.Z\"\n"
         "\n"
         "commands:\n"
         "  eval       SpaceDyn quantities of the cases of a reference-format JSON file\n"
         "  reproduce  the paper's teleoperation scenarios: CSV, plots, summary\n"
         "  teleop     one teleoperation simulation, trajectory as CSV\n"
         "  info       the link tree, masses and end points of a model (URDF, JSON, rrc7)\n"
         "  convert    a model between URDF, JSON link parameters and the built-in model\n"
         "  compose    a robot from an assembly file: a bus and the arms mounted on it\n"
         "  rt         the teleoperation loop in real time (fixed rate, latency report)\n"
         "  view       a trajectory CSV as one self-contained 3-D HTML page\n"
         "\nExit status: 0 on success, 2 on wrong usage or bad input (one line on stderr).\n";
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << "spacedyn: error: no command (commands: eval, reproduce, teleop, info, convert, "
           "compose, rt, view; "
           "see spacedyn --help)\n";
    return 2;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--help" || command == "-h" || command == "help") {
    out << usage();
    return 0;
  }
  if (command == "--version" || command == "-V") {
    out << "spacedyn " << SPACEDYN_VERSION_STRING << "\n";
    return 0;
  }
  if (command == "eval") return run_eval(rest, out, err);
  if (command == "reproduce") return run_reproduce(rest, out, err);
  if (command == "teleop") return run_teleop_command(rest, out, err);
  if (command == "info") return run_info(rest, out, err);
  if (command == "convert") return run_convert(rest, out, err);
  if (command == "compose") return run_compose(rest, out, err);
  if (command == "rt") return run_rt_command(rest, out, err);
  if (command == "view") return run_view(rest, out, err);
  err << "spacedyn: error: unknown command " << quoted(command)
      << " (commands: eval, reproduce, teleop, info, convert, compose, rt, view; see spacedyn "
         "--help)\n";
  return 2;
}

}  // namespace spacedyn::cli
