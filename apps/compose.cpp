// `spacedyn compose ASSEMBLY OUT`: the robot of an assembly file (a bus and the models mounted
// on it, docs/composition.md), written as URDF or JSON link parameters.
#include <ostream>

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
  bool help = false;
  std::vector<std::string> files;
  UrdfOptions options;
  const std::string problem = parse_in_out(args, "ASSEMBLY", help, files, options);
  if (help) {
    out << compose_usage();
    return 0;
  }
  if (!problem.empty()) return usage_error(problem);
  if (options.fixed_base || !options.end_points.empty())
    return usage_error(
        "--fixed-base and --end-point are not options of compose (the assembly file names the "
        "base type; choose end points where the model is used)");
  const std::string& output = files[1];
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
