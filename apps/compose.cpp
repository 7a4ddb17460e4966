// `spacedyn compose ASSEMBLY OUT`: the robot of an assembly file (a bus and the models mounted
// on it, docs/composition.md), written as URDF or JSON link parameters.
#include <ostream>
#include <stdexcept>

#include "convert.hpp"
#include "info.hpp"
#include "model_loader.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/assembly.hpp"

namespace spacedyn::cli {

std::string compose_usage() {
  return "usage: spacedyn compose ASSEMBLY.json OUT [--inertia warn|repair|strict] [--strict]\n"
         "  Builds the robot of an assembly file (a bus, and arms mounted at given\n"
         "  poses on it; format in docs/composition.md) and writes it to OUT, a .urdf\n"
         "  or .json file (the format follows the extension). Prints one line per\n"
         "  mounted model.\n" +
         inertia_usage() + "  Warnings go to standard error, one line each.\n";
}

int run_compose(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn compose: error: " << one_line(problem)
        << " (usage: spacedyn compose ASSEMBLY.json OUT [--inertia warn|repair|strict] "
           "[--strict])\n";
    return 2;
  };
  std::vector<std::string> files;
  UrdfOptions options;
  try {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& arg = args[k];
      if (arg == "--help" || arg == "-h") {
        out << compose_usage();
        return 0;
      }
      if (arg == "--fixed-base" || arg == "--end-point" || arg.rfind("--end-point=", 0) == 0)
        return usage_error("'" + arg.substr(0, 80) +
                           "' is not an option of compose (the assembly file names the base "
                           "type; choose end points where the model is used)");
      if (parse_model_option(args, k, options)) continue;
      if (arg.size() > 1 && arg[0] == '-')
        return usage_error("unknown option '" + arg.substr(0, 80) + "'");
      files.push_back(arg);
    }
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  }
  if (files.size() != 2)
    return usage_error(files.size() < 2 ? "needs ASSEMBLY and OUT" : "too many arguments");
  const std::string& output = files[1];
  if (!has_extension(output, ".urdf") && !has_extension(output, ".json"))
    return usage_error("OUT must end in .urdf or .json");
  try {
    const Assembly assembly = read_assembly_file(files[0], options.inertia);
    UrdfExportOptions names;
    names.robot_name = assembly.parameters.name;
    write_model_file(assembly.parameters, names, output);
    for (const InertiaWarning& w : assembly.warnings)
      err << "spacedyn compose: warning: " << one_line(w.text()) << "\n";
    for (const std::string& note : assembly.notes) out << note << "\n";
  } catch (const OutputError& e) {
    err << "spacedyn compose: error: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "spacedyn compose: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace spacedyn::cli
