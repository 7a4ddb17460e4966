// `spacedyn view`: a trajectory CSV and a model as one self-contained HTML page.
#include "view.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "info.hpp"
#include "io/files.hpp"
#include "model_loader.hpp"
#include "options.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/kinematics.hpp"
#include "viewer/embedded.hpp"

namespace spacedyn::cli {
namespace {

using Json = nlohmann::ordered_json;

// the trajectory columns after q1..qn, dq1..dqn (write_trajectory_csv_header)
const char* const kViewTailColumns[] = {"pe_x",
                                        "pe_y",
                                        "pe_z",
                                        "base_angle",
                                        "det_JJt",
                                        "sigma_min",
                                        "cTc",
                                        "orientation_error",
                                        "coupling_momentum",
                                        "travel",
                                        "path_deviation",
                                        "momentum_error",
                                        "base_x",
                                        "base_y",
                                        "base_z",
                                        "base_qw",
                                        "base_qx",
                                        "base_qy",
                                        "base_qz"};
constexpr int kViewDefaultSamples = 1500;

[[noreturn]] void csv_error(const std::string& source, std::size_t line, const std::string& rule,
                            const std::string& text) {
  throw InputError(io::shown_path(source) + ":" + std::to_string(line) + ": " + rule + ": " +
                   quoted(text));
}

// the fields of one line, split at every comma
void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// a decimal number written as the whole cell, finite; false otherwise
bool parse_cell(std::string_view cell, double& value) {
  if (cell.empty() || cell.size() > 64) return false;
  const char c = cell.front();
  if (!(c == '-' || c == '+' || c == '.' || (c >= '0' && c <= '9'))) return false;
  char buffer[65];
  cell.copy(buffer, cell.size());
  buffer[cell.size()] = '\0';
  for (std::size_t i = 0; i < cell.size(); ++i)
    if (buffer[i] == 'x' || buffer[i] == 'X') return false;  // no hexadecimal floats
  char* end = nullptr;
  errno = 0;
  value = std::strtod(buffer, &end);
  return end == buffer + cell.size() && std::isfinite(value);
}

// the lines of the text (without their line ends) as views
std::vector<std::string_view> split_lines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

// a value rounded to 7 significant digits (for what only the drawing reads)
double round7(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.7g", v);
  return std::strtod(buffer, nullptr);
}

void push_rounded(Json& array, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) array.push_back(round7(v(i)));
}

void push_quaternion(Json& array, const Eigen::Quaterniond& q, bool rounded) {
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double v : c) array.push_back(rounded ? round7(v) : v);
}

std::string html_escape(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (c == '<')
      s += "&lt;";
    else if (c == '>')
      s += "&gt;";
    else if (c == '&')
      s += "&amp;";
    else if (c == '"')
      s += "&quot;";
    else
      s += c;
  }
  return s;
}

// JSON text that may sit inside <script>: every '<' (only inside strings) escaped
std::string script_safe_json(const Json& data) {
  const std::string text = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      s += "\\u003c";
    else
      s += c;
  }
  return s;
}

// the box of the base's inertia: a uniform box of the base's mass with its principal moments,
// I_1 = m (b^2 + c^2) / 12 ...; its sides and axes (in the base frame)
void base_box(const Model& model, Json& body) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(model.inertia(0));
  const Eigen::Vector3d I = eig.eigenvalues();
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const double m = model.mass(0);
  Eigen::Vector3d side = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double s2 = m > 0 ? 6.0 * (I.sum() - 2.0 * I(i)) / m : 0.0;
    side(i) = std::isfinite(s2) && s2 > 0 ? std::sqrt(s2) : 0.0;
  }
  if (!side.allFinite() || eig.info() != Eigen::Success) {
    side.setZero();
    axes.setIdentity();
  }
  body["box"] = Json::array();
  push_rounded(body["box"], side);
  body["box_q"] = Json::array();
  push_quaternion(body["box_q"], Eigen::Quaterniond(axes).normalized(), true);
}

std::string default_output(const std::string& input) {
  if (has_extension(input, ".csv")) return input.substr(0, input.size() - 4) + ".html";
  return input + ".html";
}

}  // namespace

TrajectoryRows read_trajectory_csv(const std::string& text, const std::string& source, int num_q,
                                   int max_samples) {
  const std::vector<std::string_view> lines = split_lines(text);
  if (lines.empty() || lines[0].empty()) csv_error(source, 1, "no header line", "");
  // the header: t, q1..qn, dq1..dqn, then the fixed columns
  std::vector<std::string_view> fields;
  split_fields(lines[0], fields);
  std::vector<std::string> expected{"t"};
  for (int i = 1; i <= num_q; ++i) expected.push_back("q" + std::to_string(i));
  for (int i = 1; i <= num_q; ++i) expected.push_back("dq" + std::to_string(i));
  for (const char* c : kViewTailColumns) expected.emplace_back(c);
  int header_q = 0;
  while (header_q + 1 < static_cast<int>(fields.size()) &&
         fields[1 + header_q] == "q" + std::to_string(header_q + 1))
    ++header_q;
  if (header_q != num_q)
    csv_error(source, 1,
              "the header has " + std::to_string(header_q) + " joint columns (q1..), the model " +
                  std::to_string(num_q),
              std::string(lines[0]));
  for (std::size_t c = 0; c < expected.size(); ++c) {
    if (c >= fields.size()) {
      const bool old = c == expected.size() - 7;
      csv_error(source, 1,
                old ? "no base pose columns (base_x..base_qz; a CSV of an older spacedyn?)"
                    : "column " + std::to_string(c + 1) + " missing, expected " + expected[c],
                std::string(lines[0]));
    }
    if (fields[c] != expected[c])
      csv_error(source, 1, "column " + std::to_string(c + 1) + " is not '" + expected[c] + "'",
                std::string(fields[c]));
  }
  if (fields.size() != expected.size())
    csv_error(
        source, 1,
        std::to_string(fields.size()) + " columns, expected " + std::to_string(expected.size()),
        std::string(lines[0]));
  const std::size_t columns = expected.size();
  const std::size_t ctc = 2 * num_q + 7;  // the column that may be empty
  const std::size_t base = 2 * num_q + 13;
  // first pass: every row checked, its time kept
  std::vector<double> row(columns, 0.0);
  std::vector<double> times;
  std::vector<std::size_t> row_lines;
  const auto parse_row = [&](std::size_t k) {
    split_fields(lines[k], fields);
    if (fields.size() != columns)
      csv_error(source, k + 1,
                std::to_string(fields.size()) + " fields, expected " + std::to_string(columns),
                std::string(lines[k]));
    for (std::size_t c = 0; c < columns; ++c) {
      if (c == ctc && fields[c].empty()) {
        row[c] = std::numeric_limits<double>::quiet_NaN();
      } else if (!parse_cell(fields[c], row[c])) {
        csv_error(source, k + 1, "column '" + expected[c] + "': not a finite number",
                  std::string(fields[c]));
      }
    }
    const double norm = std::sqrt(row[base + 3] * row[base + 3] + row[base + 4] * row[base + 4] +
                                  row[base + 5] * row[base + 5] + row[base + 6] * row[base + 6]);
    if (!(std::abs(norm - 1.0) <= 1e-6))
      csv_error(source, k + 1, "base_qw..base_qz: not a unit quaternion (to 1e-6)",
                std::string(lines[k]));
  };
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty() && k + 1 == lines.size()) break;
    parse_row(k);
    if (!times.empty() && row[0] < times.back())
      csv_error(source, k + 1, "t goes back in time", std::string(fields[0]));
    times.push_back(row[0]);
    row_lines.push_back(k);
  }
  if (times.empty()) csv_error(source, lines.size() + 1, "no samples after the header", "");
  // the kept rows: evenly spaced in time, the first and the last
  std::vector<std::size_t> keep;
  const double spacing = (times.back() - times.front()) / std::max(1, max_samples);
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < times.size(); ++i) {
    const bool final = i + 1 == times.size();
    if (final || (spacing > 0 && times[i] - last >= spacing) || i == 0) {
      keep.push_back(i);
      last = times[i];
    }
  }
  // second pass: the kept rows as samples
  TrajectoryRows out;
  const int n = num_q;
  for (std::size_t i : keep) {
    parse_row(row_lines[i]);
    TeleopSample s;
    s.t = row[0];
    s.q = Eigen::Map<const Eigen::VectorXd>(row.data() + 1, n);
    s.qd = Eigen::Map<const Eigen::VectorXd>(row.data() + 1 + n, n);
    s.p_WE = Eigen::Vector3d(row[2 * n + 1], row[2 * n + 2], row[2 * n + 3]);
    s.base_angle = row[2 * n + 4];
    s.det_JJt = row[2 * n + 5];
    s.sigma_min = row[2 * n + 6];
    s.cTc = row[ctc];
    s.orientation_error = row[2 * n + 8];
    s.coupling_momentum = row[2 * n + 9];
    s.travel = row[2 * n + 10];
    s.path_deviation = row[2 * n + 11];
    s.momentum_error = row[2 * n + 12];
    s.p_WB = Eigen::Vector3d(row[base], row[base + 1], row[base + 2]);
    s.q_WB = Eigen::Quaterniond(row[base + 3], row[base + 4], row[base + 5], row[base + 6]);
    out.samples.push_back(std::move(s));
    out.lines.push_back(static_cast<int>(row_lines[i] + 1));
  }
  return out;
}

Json view_run(const Model& model, int endpoint, const std::string& name, const std::string& title,
              const std::vector<TeleopSample>& samples, const Eigen::Vector3d& direction,
              const std::string& source, const std::vector<int>& lines) {
  if (samples.empty()) throw InputError("view: no samples");
  if (endpoint < 0 || endpoint >= model.num_endpoints())
    throw InputError("view: the model has no end point " + std::to_string(endpoint));
  const int n = model.num_links();
  const int nq = model.num_q();
  Json run;
  run["name"] = name;
  run["title"] = title;
  // the model: bodies (the base with its inertia box), joints
  Json& m = run["model"];
  m["name"] = model.parameters().name;
  m["num_q"] = nq;
  m["free_base"] = model.free_base();
  m["end_point"] = endpoint;
  m["end_point_body"] = model.endpoints()[static_cast<std::size_t>(endpoint)].link;
  m["bodies"] = Json::array();
  for (int b = 0; b <= n; ++b) {
    Json body;
    body["name"] = model.body_name(b);
    body["parent"] = b == 0 ? -1 : model.parent(b);
    body["mass"] = model.mass(b);
    if (b == 0) base_box(model, body);
    m["bodies"].push_back(body);
  }
  m["joints"] = Json::array();
  for (int i = 1; i <= n; ++i)
    m["joints"].push_back(
        {{"name", model.joint_name(i)},
         {"type", model.joint_type(i) == JointType::Prismatic ? "prismatic" : "revolute"},
         {"body", i}});
  // every sample's poses from the library's kinematics
  Data data(model);
  State state(model);
  bool has_ctc = true;
  for (const TeleopSample& s : samples)
    if (std::isnan(s.cTc)) has_ctc = false;
  Json t = Json::array(), q = Json::array(), qd = Json::array(), base = Json::array(),
       end = Json::array(), joints = Json::array(), bodies = Json::array(),
       centroid = Json::array(), base_angle = Json::array(), det = Json::array(),
       sigma = Json::array(), ctc = Json::array();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TeleopSample& s = samples[k];
    const std::string where =
        (source.empty() ? name : io::shown_path(source)) +
        (k < lines.size() ? ":" + std::to_string(lines[k]) : " sample " + std::to_string(k));
    if (s.q.size() != nq || s.qd.size() != nq)
      throw InputError(where + ": " + std::to_string(s.q.size()) + " joint values, the model " +
                       std::to_string(nq));
    state.p_WB = s.p_WB;
    state.q_WB = s.q_WB.normalized();
    state.q = s.q;
    state.qd = s.qd;
    forward_kinematics(model, data, state);
    const Eigen::Vector3d& p_WE = data.p_WE[static_cast<std::size_t>(endpoint)];
    Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();
    bool finite = p_WE.allFinite();
    for (int b = 0; b <= n; ++b) {
      p_WG += model.mass(b) * data.p_WL[b];
      finite = finite && data.p_WL[b].allFinite() && data.p_WJ[b].allFinite() &&
               data.z_WJ[b].allFinite() && data.R_WL[b].allFinite();
    }
    p_WG /= model.total_mass();
    if (!finite || !p_WG.allFinite())
      throw InputError(where + ": the model's kinematics at this row are not finite");
    const double off = (p_WE - s.p_WE).norm();
    if (!(off <= 1e-6 * (1.0 + s.p_WE.norm())))
      throw InputError(where + ": pe_x..pe_z are " + std::to_string(off) +
                       " m from the model's end point " + std::to_string(endpoint) +
                       " at this q and base pose (a CSV of another model or end point?)");
    t.push_back(s.t);
    Json qk = Json::array(), qdk = Json::array();
    for (int i = 0; i < nq; ++i) {
      qk.push_back(round7(s.q(i)));
      qdk.push_back(round7(s.qd(i)));
    }
    q.push_back(qk);
    qd.push_back(qdk);
    base.push_back(
        {s.p_WB.x(), s.p_WB.y(), s.p_WB.z(), s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()});
    end.push_back({p_WE.x(), p_WE.y(), p_WE.z()});
    Json jk = Json::array(), bk = Json::array(), gk = Json::array();
    for (int b = 1; b <= n; ++b) {
      push_rounded(jk, data.p_WJ[b]);
      push_rounded(jk, data.z_WJ[b]);
    }
    for (int b = 0; b <= n; ++b) {
      push_rounded(bk, data.p_WL[b]);
      push_quaternion(bk, Eigen::Quaterniond(data.R_WL[b]).normalized(), true);
    }
    push_rounded(gk, p_WG);
    joints.push_back(jk);
    bodies.push_back(bk);
    centroid.push_back(gk);
    base_angle.push_back(s.base_angle);
    det.push_back(s.det_JJt);
    sigma.push_back(s.sigma_min);
    if (has_ctc) ctc.push_back(s.cTc);
  }
  if (direction.allFinite() && std::abs(direction.norm() - 1.0) < 1e-6) {
    run["command"] = {{"origin", end[0]},
                      {"direction", {direction.x(), direction.y(), direction.z()}}};
  }
  Json& S = run["samples"];
  S["t"] = t;
  S["q"] = q;
  S["qd"] = qd;
  S["base"] = base;
  S["end"] = end;
  S["joints"] = joints;
  S["bodies"] = bodies;
  S["centroid"] = centroid;
  S["base_angle"] = base_angle;
  S["det_JJt"] = det;
  S["sigma_min"] = sigma;
  if (has_ctc) S["cTc"] = ctc;
  return run;
}

Json view_document(const std::vector<Json>& runs,
                   const std::vector<std::vector<std::string>>& pairs) {
  Json d;
  d["format"] = "spacedyn-view";
  d["version"] = 1;
  d["runs"] = runs;
  d["pairs"] = Json::array();
  for (const auto& p : pairs) d["pairs"].push_back(p);
  return d;
}

std::string view_page(const Json& data, const std::string& title) {
  const std::string_view page = embedded::viewer_html();
  const std::pair<std::string_view, std::string> parts[] = {
      {"@TITLE@", html_escape(title)},
      {"/*@CSS@*/", std::string(embedded::viewer_css())},
      {"@DATA@", script_safe_json(data)},
      {"/*@THREE@*/", std::string(embedded::three_js())},
      {"/*@ORBIT@*/", std::string(embedded::orbit_controls_js())},
      {"/*@VIEWER@*/", std::string(embedded::viewer_js())}};
  // one pass over the template: each marker replaced once, in order
  std::string s;
  std::size_t at = 0;
  for (const auto& [marker, text] : parts) {
    const std::size_t k = page.find(marker, at);
    if (k == std::string_view::npos) throw std::logic_error("viewer.html: no marker");
    s.append(page.substr(at, k - at));
    s += text;
    at = k + marker.size();
  }
  s.append(page.substr(at));
  return s;
}

std::string view_usage() {
  return "usage: spacedyn view RUN.csv --model MODEL [-o FILE] [--endpoint K]\n"
         "         [--samples N] [--fixed-base] [--end-point NAME]\n"
         "         [--inertia warn|repair|strict] [--strict]\n"
         "  Writes one self-contained HTML page (three.js, the page's script and the run\n"
         "  embedded; opens from disk, no server or network) showing the trajectory\n"
         "  RUN.csv (spacedyn teleop's or reproduce's CSV, with the base pose columns)\n"
         "  of MODEL in 3-D, with plots of the rates and the singular measures.\n"
         "  --model MODEL  the model the run was made with: \"rrc7\" (built in), a .urdf\n"
         "                 file or a JSON model file; its q count must match RUN.csv.\n"
         "  -o, --out FILE the page (default: RUN.html beside RUN.csv, the extension .csv\n"
         "                 replaced, or .html appended to another name).\n"
         "  --endpoint K   the end point of pe_x..pe_z (default 0).\n"
         "  --samples N    keep at most N + 1 rows, evenly spaced in time (default 1500,\n"
         "                 2..100000).\n" +
         inertia_usage();
}

int run_view(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto usage_error = [&](const std::string& problem) {
    err << "spacedyn view: error: " << one_line(problem)
        << " (usage: spacedyn view RUN.csv --model MODEL [-o FILE])\n";
    return 2;
  };
  std::string input, model_spec, output;
  int endpoint = 0;
  int max_samples = kViewDefaultSamples;
  UrdfOptions options;
  try {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& arg = args[k];
      const bool has_value = k + 1 < args.size();
      if (arg == "--help" || arg == "-h") {
        out << view_usage();
        return 0;
      }
      if (arg == "--model" || arg == "-o" || arg == "--out" || arg == "--endpoint" ||
          arg == "--samples") {
        if (!has_value) return usage_error(arg + " needs a value");
        const std::string& v = args[++k];
        if (arg == "--model") {
          if (!model_spec.empty()) return usage_error("--model given twice");
          model_spec = v;
        } else if (arg == "--endpoint") {
          endpoint = static_cast<int>(parse_integer(arg, v, 0, 1000000));
        } else if (arg == "--samples") {
          max_samples = static_cast<int>(parse_integer(arg, v, 2, 100000));
        } else {
          if (!output.empty()) return usage_error(arg + " given twice");
          if (v.empty()) return usage_error(arg + " needs a file name");
          output = v;
        }
      } else if (parse_model_option(args, k, options)) {
        continue;
      } else if (arg.size() > 1 && arg[0] == '-') {
        return usage_error("unknown option " + quoted(arg));
      } else if (!input.empty()) {
        return usage_error("unexpected argument " + quoted(arg));
      } else {
        input = arg;
      }
    }
  } catch (const std::exception& e) {
    return usage_error(e.what());
  }
  if (input.empty()) return usage_error("missing RUN.csv");
  if (model_spec.empty()) return usage_error("--model MODEL is required");
  if (output.empty()) output = default_output(input);
  std::error_code same_error;
  if (std::filesystem::equivalent(input, output, same_error))
    return usage_error("the page " + cli::quoted(output) + " would replace RUN.csv");
  try {
    const UrdfImport m = load_any_model(model_spec, options);
    print_warnings(m, "view", err);
    const Model model(m.parameters);
    if (endpoint >= model.num_endpoints())
      return usage_error("--endpoint: " + std::to_string(endpoint) + " is not in 0.." +
                         std::to_string(model.num_endpoints() - 1));
    const TrajectoryRows rows =
        read_trajectory_csv(io::read_file(input), input, model.num_q(), max_samples);
    // the commanded direction: the unit vector that best explains travel = (p - p0) . d
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const TeleopSample& s : rows.samples) {
      const Eigen::Vector3d dp = s.p_WE - rows.samples.front().p_WE;
      A += dp * dp.transpose();
      b += s.travel * dp;
    }
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    if (A.allFinite() && b.allFinite() && A.norm() > 0) {
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
      svd.setThreshold(1e-9);
      direction = svd.solve(b);
    }
    const std::string name = std::filesystem::path(input).stem().string();
    const Json run =
        view_run(model, endpoint, name, name, rows.samples, direction, input, rows.lines);
    io::write_file(output, view_page(view_document({run}, {}), "spacedyn view: " + name));
  } catch (const OutputError& e) {
    err << "spacedyn view: error: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "spacedyn view: error: " << one_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace spacedyn::cli
