// `spacedyn convert IN OUT`: reads a model (built-in, URDF, JSON) and writes it
// as URDF or JSON link parameters, by OUT's extension.
#include "convert.hpp"

#include <ostream>
#include <stdexcept>

#include "info.hpp"
#include "io/files.hpp"
#include "model_loader.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/model.hpp"

namespace spacedyn::cli {

std::string convert_usage() {
  return "usage: spacedyn convert IN OUT [--fixed-base] [--end-point NAME]...\n"
         "         [--inertia warn|repair|strict] [--strict]\n"
         "  Converts a model between URDF, JSON link parameters and the built-in model.\n"
         "  IN: \"rrc7\", a .urdf file or a JSON model file; OUT: a .urdf or .json file\n"
         "  (the format follows the extension). URDF has no base type or gravity:\n"
         "  --fixed-base loads the base as fixed (JSON output records it).\n"
         "  --end-point NAME  frame or link carrying an end point, one per moving link\n"
         "                    (repeatable; replaces the model's end points). URDF: a\n"
         "                    link name, default every leaf link; JSON and rrc7: a\n"
         "                    named frame or a link (its joint point, link axes)\n" +
         inertia_usage() + "  Warnings go to standard error, one line each.\n";
}

void write_model_file(const LinkParameters& parameters, const UrdfExportOptions& names,
                      const std::string& output) {
  const bool to_urdf = has_extension(output, ".urdf");
  const std::string text =
      to_urdf ? export_urdf(parameters, names) : link_parameters_to_json(parameters);
  // what is written must read back as a valid model, before OUT is replaced
  try {
    const Model check(to_urdf ? import_urdf_string(text, output).parameters
                              : link_parameters_from_json(text, output));
  } catch (const std::exception& e) {
    throw ModelError("the written model does not read back, " + output +
                     " not written: " + e.what());
  }
  io::write_file(output, text);
}

std::string parse_in_out(const std::vector<std::string>& args, const std::string& in_name,
                         bool& help, std::vector<std::string>& files, UrdfOptions& options) {
  try {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& arg = args[k];
      if (arg == "--help" || arg == "-h") {
        help = true;
        return {};
      }
      if (parse_model_option(args, k, options)) continue;
      if (arg.size() > 1 && arg[0] == '-') return "unknown option '" + arg.substr(0, 80) + "'";
      files.push_back(arg);
    }
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  if (files.size() != 2)
    return files.size() < 2 ? "needs " + in_name + " and OUT" : "too many arguments";
  if (!has_extension(files[1], ".urdf") && !has_extension(files[1], ".json"))
    return "OUT must end in .urdf or .json";
  return {};
}

int run_convert(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn convert: error: " << one_line(problem)
        << " (usage: spacedyn convert IN OUT [--fixed-base] [--end-point NAME]... "
           "[--inertia warn|repair|strict] [--strict])\n";
    return 2;
  };
  bool help = false;
  std::vector<std::string> files;
  UrdfOptions options;
  const std::string problem = parse_in_out(args, "IN", help, files, options);
  if (help) {
    out << convert_usage();
    return 0;
  }
  if (!problem.empty()) return usage_error(problem);
  const std::string& output = files[1];
  try {
    const UrdfImport m = load_any_model(files[0], options);
    write_model_file(m.parameters, export_options(m), output);
    print_warnings(m, "convert", err);
  } catch (const OutputError& e) {
    err << "spacedyn convert: error: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "spacedyn convert: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace spacedyn::cli
