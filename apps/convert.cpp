// `spacedyn convert IN OUT`: reads a model (built-in, URDF, JSON) and writes it
// as URDF or JSON link parameters, by OUT's extension.
#include "convert.hpp"

#include <ostream>
#include <stdexcept>

#include "info.hpp"
#include "spacedyn/io/model_json.hpp"

namespace spacedyn::cli {

std::string convert_usage() {
  return "usage: spacedyn convert IN OUT [--fixed-base] [--end-point NAME]...\n"
         "  Converts a model between URDF, JSON link parameters and the built-in model.\n"
         "  IN: \"rrc7\", a .urdf file or a JSON model file; OUT: a .urdf or .json file\n"
         "  (the format follows the extension). URDF has no base type or gravity:\n"
         "  --fixed-base loads the base as fixed (JSON output records it).\n"
         "  --end-point NAME  URDF link carrying an end point (repeatable; default:\n"
         "                    every leaf link)\n";
}

int run_convert(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn convert: error: " << one_line(problem)
        << " (usage: spacedyn convert IN OUT [--fixed-base] [--end-point NAME]...)\n";
    return 2;
  };
  std::vector<std::string> files;
  UrdfOptions options;
  try {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& arg = args[k];
      if (arg == "--help" || arg == "-h") {
        out << convert_usage();
        return 0;
      }
      if (parse_model_option(args, k, options)) continue;
      if (arg.size() > 1 && arg[0] == '-')
        return usage_error("unknown option '" + arg.substr(0, 80) + "'");
      files.push_back(arg);
    }
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  }
  if (files.size() != 2)
    return usage_error(files.size() < 2 ? "needs IN and OUT" : "too many arguments");
  const std::string& output = files[1];
  const bool to_urdf = ends_with(output, ".urdf") || ends_with(output, ".URDF");
  if (!to_urdf && !ends_with(output, ".json") && !ends_with(output, ".JSON"))
    return usage_error("OUT must end in .urdf or .json");
  try {
    const UrdfImport m = load_any_model(files[0], options);
    if (to_urdf)
      write_urdf_file(m.parameters, output, export_options(m));
    else
      write_link_parameters(m.parameters, output);
  } catch (const std::exception& e) {
    err << "spacedyn convert: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace spacedyn::cli
