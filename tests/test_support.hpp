#pragma once
// Shared test helpers: random link trees and states (fixed seeds), the shared lists of random
// models, rotation maps, state motion for finite differences, the closed-form planar two-link
// arm, and matrix comparisons with readable failure messages.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/data.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/model.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/rotation.hpp"
#include "spacedyn/state.hpp"

namespace spacedyn::test {

inline const double kPi = std::acos(-1.0);
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Step and tolerance of the central finite differences of kinematic quantities.
inline constexpr double kFdStep = 1e-6;
inline constexpr double kFdTol = 1e-8;

inline constexpr ControlLaw kAllLaws[] = {ControlLaw::Pseudoinverse, ControlLaw::NullSpace,
                                          ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace,
                                          ControlLaw::DampedLeastSquares};

/// x with three significant digits.
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

/// what() of the ModelError thrown by Model(p), or a marker if none is thrown.
inline std::string model_error(const LinkParameters& p, const ModelOptions& options = {}) {
  try {
    const Model model(p, options);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "<no ModelError>";
}

// ---------------------------------------------------------------------------
// files

/// The models/ file of the built-in robot in URDF, and the first shared corpus of published
/// URDFs (outside the repository: tests that read it skip when it is absent).
inline const std::string kRrc7Urdf = std::string(SPACEDYN_SOURCE_DIR) + "/models/rrc7.urdf";
inline const std::filesystem::path kCorpusDir =
    std::filesystem::path(SPACEDYN_SOURCE_DIR) / ".." / "shared" / "urdf-corpus";
/// The second shared corpus (../shared/urdf-corpus-2, its SOURCES.md), third-party too.
inline const std::filesystem::path kCorpus2Dir =
    std::filesystem::path(SPACEDYN_SOURCE_DIR) / ".." / "shared" / "urdf-corpus-2";

/// The .urdf files of `dir` that import with default options, each as (file name, import), in
/// directory order; none when dir is absent. Refused files are skipped (test_urdf checks their
/// messages).
inline std::vector<std::pair<std::string, UrdfImport>> loadable_urdfs(
    const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, UrdfImport>> found;
  if (!std::filesystem::is_directory(dir)) return found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".urdf") continue;
    try {
      found.emplace_back(entry.path().filename().string(), import_urdf_file(entry.path().string()));
    } catch (const ModelError&) {
    }
  }
  return found;
}

/// Bytes of a file ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes text to a file (binary: the bytes as given), replacing it.
inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// tests/data/golden/<name>.
inline std::filesystem::path golden_path(const std::string& name) {
  return std::filesystem::path(SPACEDYN_TEST_DATA_DIR) / "golden" / name;
}

/// An empty directory of its own under the temporary directory, for this process (the name and
/// the process id), removed with what it holds when the test process exits.
inline std::filesystem::path temp_dir(const std::string& name) {
  struct Made {
    std::vector<std::filesystem::path> dirs;
    ~Made() {
      for (const std::filesystem::path& d : dirs) {
        std::error_code ignored;
        std::filesystem::remove_all(d, ignored);
      }
    }
  };
  static Made made;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("spacedyn_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (std::find(made.dirs.begin(), made.dirs.end(), dir) == made.dirs.end())
    made.dirs.push_back(dir);
  return dir;
}

/// A CSV file with a header line, cells as text.
struct Csv {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  double at(std::size_t row, const std::string& name) const {
    return std::stod(rows[row].at(column.at(name)));
  }
};

inline Csv read_csv(const std::filesystem::path& path) {
  Csv csv;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::stringstream h(line);
  std::size_t i = 0;
  for (std::string name; std::getline(h, name, ',');) csv.column[name] = i++;
  while (std::getline(f, line)) {
    std::vector<std::string> row;
    std::stringstream r(line);
    for (std::string cell; std::getline(r, cell, ',');) row.push_back(cell);
    csv.rows.push_back(row);
  }
  return csv;
}

/// Every number of a (nested) JSON array, in order.
inline void flatten(const nlohmann::json& j, std::vector<double>& values) {
  if (j.is_array()) {
    for (const auto& e : j) flatten(e, values);
  } else {
    values.push_back(j.get<double>());
  }
}

// ---------------------------------------------------------------------------
// comparisons

/// max |a - b| <= tol * max(1, max |b|): relative for large entries, absolute for small.
inline ::testing::AssertionResult near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                       double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  if (!a.allFinite() || !b.allFinite()) return ::testing::AssertionFailure() << "not finite";
  const double scale = std::max(1.0, b.size() ? b.cwiseAbs().maxCoeff() : 0.0);
  const double err = a.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "[", "]");
  return ::testing::AssertionFailure()
         << "max error " << err << " > " << tol << " * " << scale << "\n got:\n"
         << a.format(fmt) << "\n want:\n"
         << b.format(fmt);
}

/// `text` contains every one of `parts`.
inline ::testing::AssertionResult contains_all(const std::string& text,
                                               const std::vector<std::string>& parts) {
  for (const auto& p : parts)
    if (text.find(p) == std::string::npos)
      return ::testing::AssertionFailure() << "\"" << text << "\" lacks \"" << p << "\"";
  return ::testing::AssertionSuccess();
}

/// A JSON number array (vector) or array of rows (matrix) as a matrix; a
/// vector becomes a column.
inline Eigen::MatrixXd json_matrix(const nlohmann::json& j) {
  if (!j.is_array() || j.empty()) throw std::runtime_error("json_matrix: not a non-empty array");
  if (!j[0].is_array()) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
    return v;
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t r = 0; r < j.size(); ++r)
    for (std::size_t c = 0; c < j[r].size(); ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j[r][c].get<double>();
  return m;
}

/// tests/data/<name> parsed as JSON (throws if missing).
inline nlohmann::json read_test_json(const std::string& name) {
  const std::string path = std::string(SPACEDYN_TEST_DATA_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

// ---------------------------------------------------------------------------
// rotations

/// exp map: rotation vector -> rotation matrix.
inline Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

/// log map: rotation matrix -> rotation vector (angle < pi).
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Angular velocity (inertial) from a central difference of R(t+h), R(t-h).
inline Eigen::Vector3d angular_rate(const Eigen::Matrix3d& R_plus, const Eigen::Matrix3d& R_minus,
                                    double h) {
  return rotation_log(R_plus * R_minus.transpose()) / (2.0 * h);
}

// ---------------------------------------------------------------------------
// random models

/// Options of random_parameters; empty BB/J_type/SE are drawn at random.
struct RandomModelOptions {
  int num_links = 8;
  double prismatic_fraction = 0.3;
  BaseType base = BaseType::Free;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  std::vector<int> BB;
  std::string J_type;
  std::vector<int> SE;
};

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::Vector3d uniform_vector(std::mt19937& rng, double lo, double hi) {
  return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}

/// Uniformly distributed unit quaternion (normalised Gaussian 4-vector).
inline Eigen::Quaterniond random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

/// Inertia of a solid box of mass m with random sides, in a random orientation:
/// symmetric positive definite and obeying the triangle inequality.
inline Eigen::Matrix3d random_inertia(std::mt19937& rng, double m) {
  const Eigen::Vector3d s = uniform_vector(rng, 0.05, 0.6);
  const Eigen::Vector3d d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                          s.x() * s.x() + s.y() * s.y());
  const Eigen::Matrix3d R = random_quaternion(rng).toRotationMatrix();
  const Eigen::Matrix3d I = R * (m / 12.0 * d).asDiagonal() * R.transpose();
  return 0.5 * (I + I.transpose());
}

/// Random link tree: random parents, R and P joints (at least one P if
/// prismatic_fraction > 0), masses, inertias, mounts and end points on every
/// leaf and on some inner links.
inline LinkParameters random_parameters(unsigned seed, const RandomModelOptions& o = {}) {
  std::mt19937 rng(seed);
  const int n = o.BB.empty() ? o.num_links : static_cast<int>(o.BB.size());
  LinkParameters p;
  p.name = "random" + std::to_string(seed);
  p.base = o.base;
  p.gravity = o.gravity;
  p.BB = o.BB;
  if (p.BB.empty())
    for (int i = 1; i <= n; ++i) p.BB.push_back(std::uniform_int_distribution<int>(0, i - 1)(rng));
  p.J_type = o.J_type;
  if (p.J_type.empty()) {
    for (int i = 0; i < n; ++i) p.J_type += uniform(rng, 0, 1) < o.prismatic_fraction ? 'P' : 'R';
    if (o.prismatic_fraction > 0.0 && p.J_type.find('P') == std::string::npos)
      p.J_type[static_cast<std::size_t>(n / 2)] = 'P';
  }
  p.SE = o.SE;
  if (p.SE.empty()) {
    std::vector<int> children(static_cast<std::size_t>(n) + 1, 0);
    for (int i = 1; i <= n; ++i) ++children[static_cast<std::size_t>(p.BB[i - 1])];
    for (int i = 1; i <= n; ++i)
      p.SE.push_back(children[static_cast<std::size_t>(i)] == 0 || uniform(rng, 0, 1) < 0.3 ? 1
                                                                                            : 0);
  }
  p.m0 = uniform(rng, 4.0, 12.0);
  p.inertia0 = random_inertia(rng, p.m0);
  for (int i = 1; i <= n; ++i) {
    const int k = i - 1;
    p.m.push_back(uniform(rng, 0.5, 3.0));
    p.inertia.push_back(random_inertia(rng, p.m.back()));
    p.Qi.push_back(uniform_vector(rng, -kPi, kPi));
    p.c0.push_back(p.BB[k] == 0 ? uniform_vector(rng, -0.8, 0.8) : Eigen::Vector3d::Zero());
    p.cc[{i, i}] = uniform_vector(rng, -0.4, 0.4);
    if (p.BB[k] != 0) p.cc[{p.BB[k], i}] = uniform_vector(rng, -0.4, 0.4);
    p.ce.push_back(p.SE[k] ? uniform_vector(rng, -0.4, 0.4) : Eigen::Vector3d::Zero());
    p.Qe.push_back(p.SE[k] ? uniform_vector(rng, -kPi, kPi) : Eigen::Vector3d::Zero());
  }
  return p;
}

/// Two arms of `per_arm` revolute joints on one free base (random_parameters): end point 0 on
/// the first arm's last link, end point 1 on the second's; with `mimic`, the second arm's
/// second joint follows its first (one coordinate fewer: the mimic path of the Jacobians).
inline LinkParameters two_arm_parameters(int per_arm, unsigned seed, bool mimic = false) {
  RandomModelOptions o;
  const int n = 2 * per_arm;
  for (int i = 0; i < n; ++i) o.BB.push_back(i == per_arm ? 0 : i);
  o.J_type = std::string(static_cast<std::size_t>(n), 'R');
  o.SE.assign(static_cast<std::size_t>(n), 0);
  o.SE[static_cast<std::size_t>(per_arm - 1)] = 1;
  o.SE.back() = 1;
  LinkParameters p = random_parameters(seed, o);
  if (mimic) {
    p.mimic.assign(static_cast<std::size_t>(n), std::nullopt);
    p.mimic[static_cast<std::size_t>(per_arm + 1)] = Mimic{per_arm + 1, -0.7, 0.2};
  }
  return p;
}

/// A base with two arms (a tree): arm A = links 1-2-3, arm B = links 4-5,
/// plus a branch 6 on link 1; end points on links 3, 5 and 6.
inline LinkParameters two_arm_parameters(unsigned seed, BaseType base = BaseType::Free) {
  RandomModelOptions o;
  o.base = base;
  o.BB = {0, 1, 2, 0, 4, 1};
  o.J_type = "RPRRPR";
  o.SE = {0, 0, 1, 0, 1, 1};
  return random_parameters(seed, o);
}

/// Random state: base anywhere with a random attitude, all velocities nonzero.
inline State random_state(const Model& model, unsigned seed, double speed = 1.0) {
  std::mt19937 rng(seed);
  State s(model);
  s.p_WB = uniform_vector(rng, -1.0, 1.0);
  s.q_WB = random_quaternion(rng);
  s.v_WB = uniform_vector(rng, -speed, speed);
  s.w_WB = uniform_vector(rng, -speed, speed);
  for (int i = 0; i < model.num_q(); ++i) {
    const bool prismatic = model.joint_type(i + 1) == JointType::Prismatic;
    s.q(i) = prismatic ? uniform(rng, -0.3, 0.3) : uniform(rng, -kPi, kPi);
    s.qd(i) = uniform(rng, -speed, speed);
  }
  return s;
}

/// Random vector with entries in [-scale, scale].
inline Eigen::VectorXd random_vector(int size, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = uniform(rng, -scale, scale);
  return v;
}

/// Random loads: base wrench, joint torques and end-point wrenches all nonzero.
inline Loads random_loads(const Model& model, unsigned seed, double scale = 5.0) {
  std::mt19937 rng(seed);
  Loads l(model);
  l.F_B = uniform_vector(rng, -scale, scale);
  l.T_B = uniform_vector(rng, -scale, scale);
  for (int i = 0; i < model.num_q(); ++i) l.tau(i) = uniform(rng, -scale, scale);
  for (int k = 0; k < model.num_endpoints(); ++k)
    for (int r = 0; r < 6; ++r) l.wrench_E(r, k) = uniform(rng, -scale, scale);
  return l;
}

// ---------------------------------------------------------------------------
// shared lists of random models

/// Qi (and Qe) in multiples of pi/2 (quarter-turn mounts), optionally principal-axis
/// (diagonal) inertias.
inline LinkParameters quarter_turns(LinkParameters p, unsigned seed, bool diagonal) {
  std::mt19937 rng(seed);
  auto quarter = [&] {
    Eigen::Vector3d q;
    for (int i = 0; i < 3; ++i) q(i) = std::uniform_int_distribution<int>(-2, 2)(rng) * kPi / 2;
    return q;
  };
  for (std::size_t k = 0; k < p.BB.size(); ++k) {
    p.Qi[k] = quarter();
    if (p.SE[k]) p.Qe[k] = quarter();
    if (diagonal) p.inertia[k] = Eigen::Matrix3d(p.inertia[k].diagonal().asDiagonal());
  }
  if (diagonal) p.inertia0 = Eigen::Matrix3d(p.inertia0.diagonal().asDiagonal());
  return p;
}

/// BB of a chain of n links (link i on link i - 1).
inline std::vector<int> chain_parents(int n) {
  std::vector<int> BB;
  for (int i = 0; i < n; ++i) BB.push_back(i);
  return BB;
}

/// random_parameters on `base` with a prismatic fraction, the parents BB (empty: a random tree of
/// num_links), and a skew gravity for odd seeds, none for even ones.
inline LinkParameters random_case_parameters(unsigned seed, BaseType base, double prismatic,
                                             std::vector<int> BB = {}, int num_links = 8) {
  RandomModelOptions o;
  o.base = base;
  o.prismatic_fraction = prismatic;
  o.gravity = seed % 2 ? Eigen::Vector3d(0.3, -9.81, 1.2) : Eigen::Vector3d::Zero();
  o.BB = std::move(BB);
  o.num_links = num_links;
  return random_parameters(seed, o);
}

/// A named model of random_cases.
struct NamedParameters {
  std::string name;
  LinkParameters p;
};

/// The random cases of the fast-against-reference comparisons: for a free base and then a fixed
/// one, for each seed, a random tree (30 % prismatic; seed), a chain of 10 (seed + 10), the
/// two-arm tree (seed + 20), a revolute tree (seed + 30, if revolute_tree), quarter-turn
/// revolute tree (seed + 40, diagonal inertias but for seed 2), quarter-turn revolute chain of
/// 12 (seed + 50) and quarter-turn prismatic tree (40 %, diagonal; seed + 60); then rrc7
/// without gravity (if rrc7_no_gravity) and rrc7 under gravity (0, 0, -9.81). Names end in
/// " free" / " fixed".
inline std::vector<NamedParameters> random_cases(const std::vector<unsigned>& seeds,
                                                 bool revolute_tree, bool rrc7_no_gravity) {
  std::vector<NamedParameters> c;
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    const std::string b = base == BaseType::Free ? " free" : " fixed";
    for (const unsigned seed : seeds) {
      c.push_back({"random tree" + b, random_case_parameters(seed, base, 0.3)});
      c.push_back({"chain" + b, random_case_parameters(seed + 10, base, 0.3, chain_parents(10))});
      c.push_back({"two arms" + b, two_arm_parameters(seed + 20, base)});
      if (revolute_tree)
        c.push_back({"revolute tree" + b, random_case_parameters(seed + 30, base, 0.0)});
      c.push_back({"quarter-turn revolute tree" + b,
                   quarter_turns(random_case_parameters(seed + 40, base, 0.0), seed, seed != 2)});
      c.push_back({"quarter-turn revolute chain" + b,
                   quarter_turns(random_case_parameters(seed + 50, base, 0.0, chain_parents(12)),
                                 seed, false)});
      c.push_back({"quarter-turn prismatic tree" + b,
                   quarter_turns(random_case_parameters(seed + 60, base, 0.4), seed, true)});
    }
    LinkParameters rrc7 = rrc7_parameters();
    rrc7.base = base;
    if (rrc7_no_gravity) c.push_back({"rrc7" + b, rrc7});
    rrc7.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
    c.push_back({"rrc7 gravity" + b, rrc7});
  }
  return c;
}

/// Every structure fast path off: the general copy of a model, Model(p, general_options()).
inline ModelOptions general_options() {
  ModelOptions o;
  o.fast_paths = false;
  return o;
}

/// f(model, state, where, seed) for every case, on its default model and on its general copy,
/// at random_state(model, seed) for each of `seeds`; where names the case, copy and state.
template <class F>
void for_each_case(const std::vector<NamedParameters>& cases, std::initializer_list<unsigned> seeds,
                   F&& f) {
  for (const NamedParameters& c : cases) {
    const Model fast(c.p), general(c.p, general_options());
    for (const Model* m : {&fast, &general})
      for (const unsigned seed : seeds)
        f(*m, random_state(*m, seed),
          c.name + (m == &fast ? "" : " (general copy)") + ", state " + std::to_string(seed), seed);
  }
}

/// A random tree (30 % prismatic) on a free base (seed) and on a fixed one (seed + 1), the
/// two-arm tree on each base (seed + 2), all under `gravity`, then rrc7 on its free base under
/// rrc7_gravity.
inline std::vector<Model> tree_models(
    unsigned seed, const Eigen::Vector3d& gravity = Eigen::Vector3d::Zero(),
    const Eigen::Vector3d& rrc7_gravity = Eigen::Vector3d::Zero()) {
  std::vector<Model> models;
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    RandomModelOptions o;
    o.base = base;
    o.gravity = gravity;
    models.emplace_back(random_parameters(base == BaseType::Free ? seed : seed + 1, o));
    LinkParameters p = two_arm_parameters(seed + 2, base);
    p.gravity = gravity;
    models.emplace_back(p);
  }
  LinkParameters rrc7 = rrc7_parameters();
  rrc7.gravity = rrc7_gravity;
  models.emplace_back(rrc7);
  return models;
}

// ---------------------------------------------------------------------------
// motion of a state for finite differences

/// The state after time t along the motion with constant base twist and joint
/// rates: p_WB + v_WB t, exp(w_WB t) q_WB (inertial w), q + qd t.
inline State advance(const State& s, double t) {
  State r = s;
  r.p_WB = s.p_WB + s.v_WB * t;
  r.q_WB = Eigen::Quaterniond(rotation_exp(s.w_WB * t) * s.q_WB.toRotationMatrix());
  r.q = s.q + s.qd * t;
  return r;
}

/// The state at time t along the motion with constant accelerations (vd0, wd0,
/// qdd): base rotation from the first two Magnus terms (error O(t^4)), the
/// rest exact.
inline State advance_accelerated(const State& s, const Eigen::Vector3d& vd0,
                                 const Eigen::Vector3d& wd0, const Eigen::VectorXd& qdd, double t) {
  State r = s;
  r.p_WB = s.p_WB + s.v_WB * t + 0.5 * vd0 * t * t;
  r.v_WB = s.v_WB + vd0 * t;
  r.w_WB = s.w_WB + wd0 * t;
  const Eigen::Vector3d phi =
      s.w_WB * t + 0.5 * wd0 * t * t - s.w_WB.cross(wd0) * (t * t * t / 12.0);
  r.q_WB = Eigen::Quaterniond(rotation_exp(phi) * s.q_WB.toRotationMatrix());
  r.q = s.q + s.qd * t + 0.5 * qdd * t * t;
  r.qd = s.qd + qdd * t;
  return r;
}

/// s with the generalized velocity u = (v0, w0, qd) (free base) or qd (fixed base, whose base
/// twist is set to zero, so that advance() keeps the base still).
inline State with_generalized_velocity(const Model& model, State s, const Eigen::VectorXd& u) {
  s.v_WB.setZero();
  s.w_WB.setZero();
  if (model.free_base()) {
    s.v_WB = u.head<3>();
    s.w_WB = u.segment<3>(3);
  }
  s.qd = u.tail(model.num_q());
  return s;
}

// ---------------------------------------------------------------------------
// planar two-link arm (textbook closed form)

/// Two links in the x-y plane, joint axes along inertial z, on a fixed base.
struct TwoLink {
  double m1 = 1.3, l1 = 0.9, lc1 = 0.4, I1 = 0.11;
  double m2 = 0.8, lc2 = 0.35, I2 = 0.07;
  double g0 = 9.81;  ///< gravity along -y

  LinkParameters parameters() const {
    LinkParameters p;
    p.name = "two_link";
    p.base = BaseType::Fixed;
    p.gravity = Eigen::Vector3d(0.0, -g0, 0.0);
    p.BB = {0, 1};
    p.J_type = "RR";
    p.SE = {0, 1};
    p.m0 = 0.0;
    p.m = {m1, m2};
    // Izz given; Ixx + Iyy >= Izz keeps the triangle inequality
    p.inertia = {Eigen::Vector3d(0.7 * I1, 0.6 * I1, I1).asDiagonal(),
                 Eigen::Vector3d(0.55 * I2, 0.8 * I2, I2).asDiagonal()};
    p.c0 = {Eigen::Vector3d(0.2, 0.1, 0.0), Eigen::Vector3d::Zero()};
    p.cc[{1, 1}] = Eigen::Vector3d(-lc1, 0.0, 0.0);
    p.cc[{1, 2}] = Eigen::Vector3d(l1 - lc1, 0.0, 0.0);
    p.cc[{2, 2}] = Eigen::Vector3d(-lc2, 0.0, 0.0);
    p.ce = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0.0, 0.0)};
    p.Qi = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    p.Qe = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    return p;
  }

  Eigen::Matrix2d M(const Eigen::Vector2d& q) const {
    const double c2 = std::cos(q(1));
    Eigen::Matrix2d H;
    H(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + I2;
    H(0, 1) = H(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    H(1, 1) = m2 * lc2 * lc2 + I2;
    return H;
  }

  /// Coriolis and centrifugal torques C(q, qd) qd.
  Eigen::Vector2d c(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
    const double h = -m2 * l1 * lc2 * std::sin(q(1));
    return {h * (2.0 * qd(0) * qd(1) + qd(1) * qd(1)), -h * qd(0) * qd(0)};
  }

  /// Gravity torques (gravity along -y, x horizontal).
  Eigen::Vector2d g(const Eigen::Vector2d& q) const {
    const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
    return {(m1 * lc1 + m2 * l1) * g0 * c1 + m2 * lc2 * g0 * c12, m2 * lc2 * g0 * c12};
  }

  /// f(model, data, state, q) at rest at three configurations q (stretched, bent, folded back)
  /// of the arm's model (state.q = q).
  template <class F>
  void at_configurations(F&& f) const {
    const Model model(parameters());
    Data d(model);
    State s(model);
    for (const Eigen::Vector2d& q :
         {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.4, -1.1), Eigen::Vector2d(-2.5, 2.0)}) {
      s.q = q;
      f(model, d, s, q);
    }
  }
};

}  // namespace spacedyn::test
