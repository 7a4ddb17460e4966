// Model: validation of SpaceDyn link parameters and the derived constants.
#include "spacedyn/model.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "checks.hpp"
#include "inertia_rules.hpp"
#include "model_cache.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/rotation.hpp"

namespace spacedyn {

namespace {

std::string link_label(int i) { return "link " + std::to_string(i); }

[[noreturn]] void fail(const std::string& where, const std::string& rule) {
  throw ModelError(where + ": " + rule);
}

// a value as the message shows it (shortest round-trip-ish form, e.g. -2.5)
std::string show(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

std::string show(const Eigen::Vector3d& v) {
  return "(" + show(v(0)) + ", " + show(v(1)) + ", " + show(v(2)) + ")";
}

// a body's inertia by the shared rules (inertia_rules.hpp): a broken value is refused, a
// non-physical one follows the policy (a warning, repaired, or refused)
void check_inertia(const std::string& where, int body, const std::string& name, double m,
                   Eigen::Matrix3d& I, InertiaPolicy policy,
                   std::vector<InertiaWarning>& warnings) {
  const detail::InertiaCheck check = detail::check_inertia(m, I);
  const Eigen::Index r = check.row, c = check.col;
  switch (check.failed) {
    case detail::InertiaRule::None:
      return;
    case detail::InertiaRule::NotFinite:
      fail(where, "inertia has a NaN or infinite entry");
    case detail::InertiaRule::NotSymmetric:
      fail(where, "inertia is not symmetric (I(" + std::to_string(r) + "," + std::to_string(c) +
                      ") = " + show(I(r, c)) + " but I(" + std::to_string(c) + "," +
                      std::to_string(r) + ") = " + show(I(c, r)) + ", they differ by " +
                      show(std::abs(I(r, c) - I(c, r))) + ")");
    case detail::InertiaRule::MasslessWithInertia:
      fail(where, "mass is 0 but the inertia is not (a body without mass has no inertia)");
    case detail::InertiaRule::NotSemiDefinite:
    case detail::InertiaRule::Triangle:
      break;
  }
  InertiaWarning w;
  w.element = where + " '" + name + "'";
  w.body = body;
  w.rule = check.failed == detail::InertiaRule::Triangle ? "breaks the triangle inequality"
                                                         : "is not positive semi-definite";
  w.detail = detail::describe(check);
  w.moments = check.moments;
  if (policy == InertiaPolicy::Strict)
    fail(where, "inertia " + w.rule + ": " + w.detail + " (strict inertia policy)");
  if (policy == InertiaPolicy::Repair) {
    I = detail::balanced_inertia(I);
    w.repaired = true;
    w.repaired_moments = I.diagonal();
  }
  warnings.push_back(std::move(w));
}

void check_finite(const std::string& where, const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) fail(where, std::string(field) + " has a NaN or infinite entry");
}

// every Model gets its own id (copies keep it): Data remembers the model it was made for
std::atomic<std::uint64_t> g_next_model_id{1};

// the rule of one name: empty string if it is non-empty UTF-8 without control characters
std::string name_problem(const std::string& name) {
  if (name.empty()) return "name is empty";
  const auto* b = reinterpret_cast<const unsigned char*>(name.data());
  const std::size_t n = name.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      return "name " + detail::quoted(name) + " has a control character (byte " +
             std::to_string(i) + " is " + code + ")";
    }
    if (c < 0x80) {
      ++i;
      continue;
    }
    // UTF-8: the sequence length from the lead byte, no overlong forms, no surrogates, at
    // most U+10FFFF
    int len = 0;
    unsigned int cp = 0;
    if (c >= 0xc2 && c <= 0xdf)
      len = 2, cp = c & 0x1f;
    else if (c >= 0xe0 && c <= 0xef)
      len = 3, cp = c & 0x0f;
    else if (c >= 0xf0 && c <= 0xf4)
      len = 4, cp = c & 0x07;
    bool valid = len > 0 && i + static_cast<std::size_t>(len) <= n;
    for (int k = 1; valid && k < len; ++k) {
      valid = (b[i + k] & 0xc0) == 0x80;
      cp = (cp << 6) | (b[i + k] & 0x3f);
    }
    if (valid)
      valid = !(len == 3 && cp < 0x800) && !(len == 4 && (cp < 0x10000 || cp > 0x10ffff)) &&
              !(cp >= 0xd800 && cp <= 0xdfff);
    if (!valid)
      return "name " + detail::quoted(name) + " is not valid UTF-8 (at byte " + std::to_string(i) +
             ")";
    i += static_cast<std::size_t>(len);
  }
  return {};
}

}  // namespace

std::string check_names(const LinkParameters& p) {
  if (!p.base_name.empty()) {
    const std::string bad = name_problem(p.base_name);
    if (!bad.empty()) return "base: " + bad;
  }
  std::unordered_map<std::string_view, int> seen;  // name -> body (0 = base)
  seen.reserve(p.link_names.size() + 1);
  seen.emplace(p.base_name.empty() ? std::string_view("base") : std::string_view(p.base_name), 0);
  for (std::size_t k = 0; k < p.link_names.size(); ++k) {
    const std::string& name = p.link_names[k];
    const std::string where = link_label(static_cast<int>(k) + 1) + ": ";
    const std::string bad = name_problem(name);
    if (!bad.empty()) return where + bad;
    const auto [it, fresh] = seen.emplace(std::string_view(name), static_cast<int>(k) + 1);
    if (!fresh)
      return where + "name " + detail::quoted(name) + " is also the name of " +
             (it->second == 0 ? std::string("the base") : link_label(it->second));
  }
  return {};
}

std::string check_joint_limits(const JointLimits& l) {
  const std::pair<const char*, double> fields[] = {
      {"lower", l.lower}, {"upper", l.upper}, {"effort", l.effort}, {"velocity", l.velocity}};
  for (const auto& [field, value] : fields)
    if (!std::isfinite(value)) return std::string(field) + " is NaN or infinite";
  if (l.lower > l.upper) return "lower = " + show(l.lower) + " > upper = " + show(l.upper);
  return {};
}

namespace {

// mimic: n entries or none; each follows another joint with finite numbers, and following the
// chain from any joint ends at an independent joint within n steps (else a cycle)
std::string check_mimic(const LinkParameters& p) {
  const std::size_t n = p.BB.size();
  if (p.mimic.empty()) return {};
  if (p.mimic.size() != n)
    return "model: mimic has " + std::to_string(p.mimic.size()) + " entries but BB has " +
           std::to_string(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!p.mimic[k]) continue;
    const Mimic& m = *p.mimic[k];
    const std::string where = "joint " + std::to_string(k + 1) + ": mimic: ";
    if (m.joint < 1 || static_cast<std::size_t>(m.joint) > n)
      return where + "follows joint " + std::to_string(m.joint) + ", not 1.." + std::to_string(n);
    if (static_cast<std::size_t>(m.joint) == k + 1) return where + "follows itself";
    if (!std::isfinite(m.multiplier)) return where + "multiplier is NaN or infinite";
    if (!std::isfinite(m.offset)) return where + "offset is NaN or infinite";
  }
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t j = k, steps = 0;
    while (p.mimic[j] && steps <= n) j = static_cast<std::size_t>(p.mimic[j]->joint - 1), ++steps;
    if (steps > n)
      return "joint " + std::to_string(k + 1) + ": mimic: follows joint " +
             std::to_string(p.mimic[k]->joint) + ", and the chain of mimics from it comes back " +
             "(a cycle)";
  }
  return {};
}

}  // namespace

std::string check_joints(const LinkParameters& p) {
  const std::size_t n = p.BB.size();
  for (const auto& [field, size] : {std::make_pair("joint_names", p.joint_names.size()),
                                    std::make_pair("joint_limits", p.joint_limits.size())})
    if (size != 0 && size != n)
      return std::string("model: ") + field + " has " + std::to_string(size) +
             " entries but BB has " + std::to_string(n);
  std::unordered_map<std::string_view, std::size_t> seen;  // name -> joint (1-based)
  seen.reserve(p.joint_names.size());
  for (std::size_t k = 0; k < p.joint_names.size(); ++k) {
    const std::string& name = p.joint_names[k];
    const std::string where = "joint " + std::to_string(k + 1) + ": ";
    const std::string bad = name_problem(name);
    if (!bad.empty()) return where + bad;
    const auto [it, fresh] = seen.emplace(std::string_view(name), k + 1);
    if (!fresh)
      return where + "name " + detail::quoted(name) + " is also the name of joint " +
             std::to_string(it->second);
  }
  for (std::size_t k = 0; k < p.joint_limits.size(); ++k) {
    if (!p.joint_limits[k]) continue;
    const std::string bad = check_joint_limits(*p.joint_limits[k]);
    if (!bad.empty()) return "joint " + std::to_string(k + 1) + ": limits: " + bad;
  }
  return check_mimic(p);
}

namespace {

// body names (as Model gives them: "base", "link<i>" by default) -> body
std::unordered_map<std::string, int> body_names(const LinkParameters& p) {
  const int n = p.num_q();
  const bool named_links = static_cast<int>(p.link_names.size()) == n;
  std::unordered_map<std::string, int> bodies;
  bodies.emplace(p.base_name.empty() ? std::string("base") : p.base_name, 0);
  for (int i = 1; i <= n; ++i)
    bodies.emplace(
        named_links ? p.link_names[static_cast<std::size_t>(i - 1)] : "link" + std::to_string(i),
        i);
  return bodies;
}

}  // namespace

std::string check_frames(const LinkParameters& p) {
  const int n = p.num_q();
  const std::unordered_map<std::string, int> bodies = body_names(p);
  std::unordered_map<std::string_view, std::size_t> seen;  // frame name -> frame
  for (std::size_t f = 0; f < p.frames.size(); ++f) {
    const FrameParameters& frame = p.frames[f];
    const std::string where = "frame " + std::to_string(f);
    if (const std::string bad = name_problem(frame.name); !bad.empty()) return where + ": " + bad;
    if (const auto [it, fresh] = seen.emplace(std::string_view(frame.name), f); !fresh)
      return where + ": name " + detail::quoted(frame.name) + " is also the name of frame " +
             std::to_string(it->second);
    if (const auto it = bodies.find(frame.name); it != bodies.end())
      return where + ": name " + detail::quoted(frame.name) + " is also the name of " +
             (it->second == 0 ? std::string("the base") : link_label(it->second));
    const std::string label = where + " " + detail::quoted(frame.name);
    if (frame.body < 0 || frame.body > n)
      return label + ": body " + std::to_string(frame.body) + " is not 0.." + std::to_string(n);
    if (!frame.p_LF.allFinite()) return label + ": p_LF has a NaN or infinite entry";
    if (!frame.Qf.allFinite()) return label + ": Qf has a NaN or infinite entry";
  }
  return {};
}

LinkParameters with_end_points(const LinkParameters& parameters,
                               const std::vector<std::string>& names) {
  LinkParameters p = parameters;
  const std::size_t n = p.BB.size();
  p.SE.assign(n, 0);
  p.ce.assign(n, Eigen::Vector3d::Zero());
  p.Qe.assign(n, Eigen::Vector3d::Zero());
  const std::unordered_map<std::string, int> bodies = body_names(p);
  std::vector<const std::string*> chosen(n + 1, nullptr);  // the name that put link i's end point
  for (const std::string& name : names) {
    const std::string label = "end point " + detail::quoted(name) + ": ";
    int body = -1;
    Eigen::Vector3d ce = Eigen::Vector3d::Zero(), Qe = Eigen::Vector3d::Zero();
    const auto frame = std::find_if(p.frames.begin(), p.frames.end(),
                                    [&](const FrameParameters& f) { return f.name == name; });
    if (frame != p.frames.end()) {
      body = frame->body;
      ce = frame->p_LF;
      Qe = frame->Qf;
    } else if (const auto it = bodies.find(name); it != bodies.end()) {
      // a link's own frame: on its joint, with the link axes (as the URDF export writes it)
      body = it->second;
      if (const auto cc = p.cc.find({body, body}); cc != p.cc.end()) ce = cc->second;
    } else {
      throw ModelError(label + "no frame or link of that name");
    }
    if (body < 0 || body > static_cast<int>(n))
      throw ModelError(label + "body " + std::to_string(body) + " is not 0.." + std::to_string(n));
    if (body == 0) throw ModelError(label + "is on the base; end points must be on moving links");
    const std::size_t k = static_cast<std::size_t>(body - 1);
    if (chosen[static_cast<std::size_t>(body)])
      throw ModelError(label + "link " +
                       detail::quoted(p.link_names.size() == n ? p.link_names[k]
                                                               : "link" + std::to_string(body)) +
                       " already carries end point " +
                       detail::quoted(*chosen[static_cast<std::size_t>(body)]) +
                       " (one end point per moving link)");
    chosen[static_cast<std::size_t>(body)] = &name;
    p.SE[k] = 1;
    p.ce[k] = ce;
    p.Qe[k] = Qe;
  }
  return p;
}

std::string InertiaWarning::text() const {
  std::string s =
      source.empty() ? "" : source + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
  s += element + ": inertia " + rule + ": " + detail;
  if (repaired)
    s += "; repaired: principal moments " + show(moments) + " -> " + show(repaired_moments) +
         " kg m^2";
  return s;
}

SignedAxes round_to_signed_axes(Eigen::Matrix3d& R) {
  SignedAxes a;
  for (int j = 0; j < 3; ++j) {
    int count = 0;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(R(i, j)) <= 1e-15) continue;
      if (std::abs(std::abs(R(i, j)) - 1.0) > 1e-15) return SignedAxes{};
      a.axis[j] = i;
      a.sign[j] = R(i, j) > 0.0 ? 1.0 : -1.0;
      ++count;
    }
    if (count != 1) return SignedAxes{};
  }
  R.setZero();
  for (int j = 0; j < 3; ++j) R(a.axis[j], j) = a.sign[j];
  a.valid = true;
  return a;
}

Model::Model(LinkParameters p, ModelOptions options)
    : params_(std::move(p)), options_(options), id_(g_next_model_id.fetch_add(1)) {
  const LinkParameters& lp = params_;
  n_ = lp.num_q();
  nq_ = n_;
  base_ = lp.base;
  nv_ = n_ + (free_base() ? 6 : 0);

  // sizes agree with num_q
  auto check_size = [&](const char* field, std::size_t size) {
    if (static_cast<int>(size) != n_)
      fail("model", std::string(field) + " has " + std::to_string(size) + " entries but BB has " +
                        std::to_string(n_));
  };
  check_size("J_type", lp.J_type.size());
  check_size("SE", lp.SE.size());
  check_size("m", lp.m.size());
  check_size("inertia", lp.inertia.size());
  check_size("c0", lp.c0.size());
  check_size("ce", lp.ce.size());
  check_size("Qi", lp.Qi.size());
  check_size("Qe", lp.Qe.size());
  if (!lp.link_names.empty()) check_size("link_names", lp.link_names.size());
  if (const std::string bad = check_names(lp); !bad.empty()) throw ModelError(bad);
  if (const std::string bad = check_joints(lp); !bad.empty()) throw ModelError(bad);
  if (const std::string bad = check_frames(lp); !bad.empty()) throw ModelError(bad);
  frames_.reserve(lp.frames.size());
  for (const FrameParameters& f : lp.frames)
    frames_.push_back(Frame{f.name, f.body, f.p_LF, rpy_to_rotation(f.Qf)});
  if (!lp.gravity.allFinite()) fail("model", "gravity has a NaN or infinite entry");
  gravity_ = lp.gravity;

  // base body: any mass >= 0 (a free base's system is checked below)
  if (!std::isfinite(lp.m0)) fail("base", "mass m0 is NaN or infinite");
  if (lp.m0 < 0.0) fail("base", "mass m0 is negative (m0 = " + show(lp.m0) + ")");
  // a massless fixed base never moves: its inertia0 is not read (only finite)
  if (base_ == BaseType::Fixed && lp.m0 == 0.0) {
    if (!lp.inertia0.allFinite()) fail("base", "inertia has a NaN or infinite entry");
  } else {
    check_inertia("base", 0, lp.base_name.empty() ? "base" : lp.base_name, lp.m0, params_.inertia0,
                  options_.inertia, warnings_);
  }

  parent_.assign(n_ + 1, -1);
  joint_type_.assign(n_ + 1, JointType::Revolute);
  mass_.assign(n_ + 1, 0.0);
  inertia_.assign(n_ + 1, Eigen::Matrix3d::Zero());
  p_PJ_.assign(n_ + 1, Eigen::Vector3d::Zero());
  p_LJ_.assign(n_ + 1, Eigen::Vector3d::Zero());
  R_PJ_.assign(n_ + 1, Eigen::Matrix3d::Identity());
  names_.assign(n_ + 1, "");
  joint_names_.assign(n_ + 1, "");
  joint_limits_.assign(n_ + 1, std::nullopt);
  endpoint_of_link_.assign(n_ + 1, -1);
  mass_[0] = lp.m0;
  inertia_[0] = lp.inertia0;
  names_[0] = lp.base_name.empty() ? "base" : lp.base_name;
  total_mass_ = lp.m0;

  // topology first: the cc rule below depends on BB
  for (int i = 1; i <= n_; ++i) {
    const int bb = lp.BB[i - 1];
    if (bb < 0 || bb >= i)
      fail(link_label(i), "parent BB = " + std::to_string(bb) + " must satisfy 0 <= BB[i] < i");
  }

  // cc entries: only (i, i) and (BB[j], j) carry meaning; others must be zero
  for (const auto& [key, v] : lp.cc) {
    const auto [i, j] = key;
    const std::string where = "cc(" + std::to_string(i) + "," + std::to_string(j) + ")";
    if (i < 1 || i > n_ || j < 1 || j > n_)
      fail(where, "link index out of range 1.." + std::to_string(n_));
    check_finite(where, "vector", v);
    const bool meaningful = (i == j) || (lp.BB[j - 1] == i);
    if (!meaningful && !v.isZero(0.0))
      fail(where, "link " + std::to_string(i) + " is not the parent of link " + std::to_string(j) +
                      ", so this entry would be ignored; remove it");
  }
  auto cc = [&](int i, int j) -> Eigen::Vector3d {
    auto it = lp.cc.find({i, j});
    return it == lp.cc.end() ? Eigen::Vector3d::Zero() : it->second;
  };

  for (int i = 1; i <= n_; ++i) {
    const std::string where = link_label(i);
    const int k = i - 1;
    const int bb = lp.BB[k];
    parent_[i] = bb;
    const char jt = lp.J_type[k];
    if (jt == 'R')
      joint_type_[i] = JointType::Revolute;
    else if (jt == 'P')
      joint_type_[i] = JointType::Prismatic;
    else
      fail(where, std::string("joint type '") + jt + "' is not R or P");
    if (!std::isfinite(lp.m[k])) fail(where, "mass is NaN or infinite");
    if (lp.m[k] < 0.0) fail(where, "mass is negative (m = " + show(lp.m[k]) + ")");
    check_inertia(where, i, lp.link_names.empty() ? "link" + std::to_string(i) : lp.link_names[k],
                  lp.m[k], params_.inertia[k], options_.inertia, warnings_);
    check_finite(where, "c0", lp.c0[k]);
    check_finite(where, "ce", lp.ce[k]);
    check_finite(where, "Qi", lp.Qi[k]);
    check_finite(where, "Qe", lp.Qe[k]);
    if (lp.SE[k] != 0 && lp.SE[k] != 1)
      fail(where, "SE must be 0 or 1 (SE = " + std::to_string(lp.SE[k]) + ")");
    if (bb != 0 && !lp.c0[k].isZero(0.0))
      fail(where, "c0 is nonzero but the link is not attached to the base (BB = " +
                      std::to_string(bb) + ")");
    if (lp.SE[k] == 0 && (!lp.ce[k].isZero(0.0) || !lp.Qe[k].isZero(0.0)))
      fail(where, "ce or Qe is nonzero but the link has no end point (SE = 0; ce = " +
                      show(lp.ce[k]) + ", Qe = " + show(lp.Qe[k]) + ")");

    mass_[i] = lp.m[k];
    inertia_[i] = lp.inertia[k];
    total_mass_ += lp.m[k];
    p_PJ_[i] = bb == 0 ? lp.c0[k] : cc(bb, i);
    p_LJ_[i] = cc(i, i);
    R_PJ_[i] = rpy_to_rotation(lp.Qi[k]);
    names_[i] = lp.link_names.empty() ? "link" + std::to_string(i) : lp.link_names[k];
    joint_names_[i] = lp.joint_names.empty() ? "joint" + std::to_string(i) : lp.joint_names[k];
    if (!lp.joint_limits.empty()) joint_limits_[i] = lp.joint_limits[k];

    // end points in increasing link order, each with its chain from the base
    if (lp.SE[k] == 1) {
      EndPoint e;
      e.link = i;
      e.p_LE = lp.ce[k];
      e.R_LE = rpy_to_rotation(lp.Qe[k]);
      for (int b = i; b != 0; b = parent_[b]) e.chain.push_back(b);  // O(depth)
      std::reverse(e.chain.begin(), e.chain.end());
      endpoint_of_link_[i] = static_cast<int>(endpoints_.size());
      endpoints_.push_back(std::move(e));
    }
  }
  // derived constants must be finite: the total mass (every subtree's is at most that, all
  // masses being >= 0), the joint-to-joint offsets, the composite constants
  if (!std::isfinite(total_mass_))
    fail("model",
         "total mass m0 + sum m_i is not finite (it overflows: " + show(total_mass_) + " kg)");
  p_JJ_.assign(n_ + 1, Eigen::Vector3d::Zero());
  for (int b = 1; b <= n_; ++b) {
    p_JJ_[b] = p_PJ_[b] - p_LJ_[parent_[b]];
    if (!p_JJ_[b].allFinite())
      fail(link_label(b),
           "the offset from the parent's joint to this joint (p_PJ - p_LJ of the parent) is not "
           "finite (it overflows)");
  }
  // composite constants: body b about its joint point (centroid at -p_LJ, parallel axis
  // I + m ((c.c) 1 - c c')), its subtree mass, and each revolute child's subtree mass at
  // the child's joint point (children have larger indices: subtree masses first)
  auto cache = std::make_shared<detail::ModelCache>();
  auto& composite = cache->composite_constants;
  std::vector<double> subtree_mass(mass_);
  for (int b = n_; b >= 1; --b) subtree_mass[parent_[b]] += subtree_mass[b];
  composite.resize(10, n_ + 1);
  for (int b = 0; b <= n_; ++b) {
    const Eigen::Vector3d c = b == 0 ? Eigen::Vector3d::Zero() : p_LJ_[b];
    const Eigen::Matrix3d I =
        inertia_[b] +
        mass_[b] * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    composite.col(b) = detail::pack_inertia(subtree_mass[b], -mass_[b] * c, I);
  }
  for (int b = 1; b <= n_; ++b) {
    if (joint_type_[b] != JointType::Revolute) continue;
    const Eigen::Vector3d& r = p_JJ_[b];
    const double m = subtree_mass[b];
    composite.col(parent_[b]) += detail::pack_inertia(
        0.0, m * r, m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  }
  for (int b = 0; b <= n_; ++b)
    if (!composite.col(b).allFinite())
      fail(b == 0 ? std::string("base") : link_label(b),
           "the composite inertia constants (its inertia about its joint point, its children's "
           "subtree masses at their joint points) are not finite (they overflow)");
  // a mass matrix positive definite at q = 0 (inertia_rules.hpp)
  for (const detail::TreeProblem& pr : detail::check_mass_distribution(lp)) {
    const std::string child = pr.child > 0 ? "joint " + std::to_string(pr.child) : "";
    fail(pr.body == 0 ? (pr.kind == detail::TreeProblem::NoSystemMass ? "model" : "base")
                      : link_label(pr.body),
         detail::describe(pr, "joint " + std::to_string(pr.body), child));
  }
  // quarter-turn joint mounts and end-point frames as signed axes
  R_PJ_axes_.assign(n_ + 1, SignedAxes{});
  for (int b = 1; b <= n_; ++b) R_PJ_axes_[b] = round_to_signed_axes(R_PJ_[b]);
  for (EndPoint& e : endpoints_) e.R_LE_axes = round_to_signed_axes(e.R_LE);
  // without the fast paths: the same rounded rotations, none of them flagged
  if (!options_.fast_paths) {
    for (SignedAxes& a : R_PJ_axes_) a = SignedAxes{};
    for (EndPoint& e : endpoints_) e.R_LE_axes = SignedAxes{};
  }
  // the mounts' derived permutations and sign pairs, and their pairs for inertia_matrix
  cache->mounts.assign(n_ + 1, detail::SignedMount{});
  cache->joint_pairs.resize(12, n_ + 1);
  for (int b = 0; b <= n_; ++b) {
    detail::SignedMount& m = cache->mounts[b];
    static_cast<SignedAxes&>(m) = R_PJ_axes_[b];
    m.permutation = m.axis[0] * 3 + m.axis[1];
    m.sign_pair[0] = m.sign[1] * m.sign[2];
    m.sign_pair[1] = m.sign[0] * m.sign[2];
    m.sign_pair[2] = m.sign[0] * m.sign[1];
    for (int i = 0; i < 3; ++i) {
      cache->joint_pairs(2 * i, b) = cache->joint_pairs(2 * i + 1, b) = p_JJ_[b](i);
      cache->joint_pairs(6 + 2 * i, b) = cache->joint_pairs(7 + 2 * i, b) = m.sign[i];
    }
  }
  cache->all_revolute = true;
  for (int b = 1; b <= n_; ++b)
    cache->all_revolute = cache->all_revolute && joint_type_[b] == JointType::Revolute;
  cache->revolute_quarter_turns = options_.fast_paths && cache->all_revolute;
  for (int b = 1; b <= n_; ++b)
    cache->revolute_quarter_turns = cache->revolute_quarter_turns && R_PJ_axes_[b].valid;
  cache->hh_tree = detail::tree_ldlt_pattern(*this);
  cache->crba_tree_ldlt = n_ > detail::kTreeLdltMaxDenseJoints;
  cache_ = std::move(cache);
  // inertias given in principal axes rotate to the inertial frame in fewer flops
  inertia_diagonal_.assign(n_ + 1, 0);
  for (int b = 0; b <= n_; ++b) {
    const Eigen::Matrix3d& I = inertia_[b];
    inertia_diagonal_[b] =
        options_.fast_paths && I(0, 1) == 0.0 && I(0, 2) == 0.0 && I(1, 2) == 0.0;
  }
  couple_mimic_joints();
}

// Joint i's coordinate, multiplier and offset through its chain of mimics (checked acyclic by
// check_joints); with mimic joints the independent joints keep their order as coordinates and
// the model without the mimic data is built for the algorithms to run on.
void Model::couple_mimic_joints() {
  const LinkParameters& lp = params_;
  mimic_.assign(n_ + 1, std::nullopt);
  coordinate_.assign(n_ + 1, -1);
  multiplier_.assign(n_ + 1, 1.0);
  offset_.assign(n_ + 1, 0.0);
  coordinate_joint_.clear();
  for (int i = 1; i <= n_; ++i) {
    if (!lp.mimic.empty()) mimic_[i] = lp.mimic[i - 1];
    if (mimic_[i]) continue;
    coordinate_[i] = static_cast<int>(coordinate_joint_.size());
    coordinate_joint_.push_back(i);
  }
  nq_ = static_cast<int>(coordinate_joint_.size());
  if (nq_ == n_) return;
  // q_i = a q_j + b with q_j = a' q_r + b': q_i = (a a') q_r + (a b' + b)
  for (int i = 1; i <= n_; ++i) {
    double a = 1.0, b = 0.0;
    int j = i;
    for (; mimic_[j]; j = mimic_[j]->joint) {
      b += a * mimic_[j]->offset;
      a *= mimic_[j]->multiplier;
    }
    coordinate_[i] = coordinate_[j];
    multiplier_[i] = a;
    offset_[i] = b;
  }
  nv_ = nq_ + (free_base() ? 6 : 0);
  LinkParameters independent = lp;
  independent.mimic.clear();
  body_ = std::make_shared<const Model>(std::move(independent), options_);
}

int Model::body_index(const std::string& name) const {
  for (int b = 0; b <= n_; ++b)
    if (names_[b] == name) return b;
  return -1;
}

int Model::joint_index(const std::string& name) const {
  for (int i = 1; i <= n_; ++i)
    if (joint_names_[i] == name) return i;
  return -1;
}

int Model::frame_index(const std::string& name) const {
  for (std::size_t f = 0; f < frames_.size(); ++f)
    if (frames_[f].name == name) return static_cast<int>(f);
  return -1;
}

const char* Model::joint_type_name(int i) const {
  if (joint_type_[i] == JointType::Prismatic) return "prismatic";
  return joint_limits_[i] ? "revolute" : "continuous";
}

int Model::endpoint_index(const std::string& link_name) const {
  const int b = body_index(link_name);
  return b < 1 ? -1 : endpoint_of_link_[b];
}

}  // namespace spacedyn
