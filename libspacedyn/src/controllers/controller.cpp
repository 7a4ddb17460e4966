// The five teleoperation laws on the generalized Jacobian. Every law works in
// the SVD J_GJ = U diag(sigma) V', G = J' U = V diag(sigma):
// qd = G diag(w_i) U' x with w_i = 1/sigma_i^2 (pseudoinverse),
// 1/(sigma_i^2 + lambda^2) (DLS) or prod_{j != i} sigma_j^2 (adjugate).
#include "spacedyn/controllers/controller.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <sstream>

#include "../checks.hpp"
#include "../passes.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/generalized_jacobian.hpp"

namespace spacedyn {

namespace {
constexpr ControlLaw kLaws[] = {ControlLaw::Pseudoinverse, ControlLaw::NullSpace,
                                ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace,
                                ControlLaw::DampedLeastSquares};
constexpr const char* kLawNames[] = {"pinv", "nsm", "sc_pinv", "sc_nsm", "dls"};
}  // namespace

const char* law_name(ControlLaw law) {
  for (int i = 0; i < 5; ++i)
    if (law == kLaws[i]) return kLawNames[i];
  return "?";
}

bool law_from_name(const std::string& name, ControlLaw& law) {
  for (int i = 0; i < 5; ++i)
    if (name == kLawNames[i]) {
      law = kLaws[i];
      return true;
    }
  return false;
}

const char* law_names() { return "pinv, nsm, sc_pinv, sc_nsm, dls"; }

JacobianSvd::JacobianSvd(int n)
    : G(Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(n, 6)),
      GU(Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(n + 6, 6)) {}

namespace {

// the 15 column pairs of a sweep in round-robin order: five rounds of three
// disjoint pairs, whose rotations are independent (the CPU overlaps them)
constexpr int kPairs[15][2] = {{0, 1}, {2, 5}, {3, 4}, {0, 2}, {1, 3}, {4, 5}, {0, 3}, {2, 4},
                               {1, 5}, {0, 4}, {3, 5}, {1, 2}, {0, 5}, {1, 4}, {2, 3}};

// One-sided Jacobi (Golub & Van Loan 8.6.3) on the columns of GU = [G; U]
// ((n + 6) x 6): pairs of columns of G are rotated until orthogonal to 1e-15
// relative, the same rotations applied to U. Column norms of G are
// recomputed per sweep and updated per rotation. Returns the sweeps done.
template <int N>
int jacobi_sweeps(double* GU, int n) {
  using Column = Eigen::Matrix < double, N<0 ? Eigen::Dynamic : N + 6, 1>;  // fixed: no allocation
  using GColumn = Eigen::Matrix<double, N, 1>;
  const int g_rows = N > 0 ? N : n, rows = g_rows + 6;
  auto col = [&](int i) { return Eigen::Map<Column>(GU + i * rows, rows); };
  auto gcol = [&](int i) { return Eigen::Map<GColumn>(GU + i * rows, g_rows); };
  for (int sweep = 1; sweep <= 30; ++sweep) {
    double norm2[6];
    for (int i = 0; i < 6; ++i) norm2[i] = gcol(i).squaredNorm();
    bool rotated = false, large = false;  // large: a rotation of |g| / sqrt(a b) >= 1e-9
    for (int round = 0; round < 5; ++round) {
      // the three rotations of a round, formed together (independent sqrt and div chains)
      double g[3], c[3], s[3];
      bool rotate[3];
      for (int q = 0; q < 3; ++q) {
        const int i = kPairs[3 * round + q][0], j = kPairs[3 * round + q][1];
        g[q] = gcol(i).dot(gcol(j));
        const double ab = norm2[i] * norm2[j];
        rotate[q] = g[q] * g[q] > 1e-30 * ab;
        large = large || g[q] * g[q] >= 1e-18 * ab;
      }
      if (!(rotate[0] || rotate[1] || rotate[2])) continue;
      rotated = true;
      for (int q = 0; q < 3; ++q) {
        const int i = kPairs[3 * round + q][0], j = kPairs[3 * round + q][1];
        // the rotation zeroing g: t = sign(d) 2g / (|d| + r) (the root of
        // t^2 + 2 zeta t - 1 = 0 of least modulus, zeta = d / 2g), c = 1 / sqrt(1 + t^2)
        const double a = norm2[i], b = norm2[j], gq = rotate[q] ? g[q] : 1.0;  // finite if unused
        const double d = b - a, r = std::sqrt(d * d + 4.0 * gq * gq), p = std::abs(d) + r;
        const double inv_q = 1.0 / std::sqrt(p * p + 4.0 * gq * gq), sign = d >= 0.0 ? 2.0 : -2.0;
        c[q] = rotate[q] ? p * inv_q : 1.0;
        s[q] = rotate[q] ? sign * gq * inv_q : 0.0;
        const double tg = rotate[q] ? sign * gq * gq / p : 0.0;  // t g
        norm2[i] = a - tg;
        norm2[j] = b + tg;
      }
      for (int q = 0; q < 3; ++q) {
        const int i = kPairs[3 * round + q][0], j = kPairs[3 * round + q][1];
        if (s[q] == 0.0) continue;
        if constexpr (N > 0) {
          const Column x = col(i), y = col(j);
          col(i) = c[q] * x - s[q] * y;
          col(j) = s[q] * x + c[q] * y;
        } else {
          for (int k = 0; k < rows; ++k) {
            const double x = GU[i * rows + k], y = GU[j * rows + k];
            GU[i * rows + k] = c[q] * x - s[q] * y;
            GU[j * rows + k] = s[q] * x + c[q] * y;
          }
        }
      }
    }
    // done; or converged quadratically: after rotations below 1e-9 the pairs
    // are orthogonal to ~1e-18, no checking sweep needed
    if (!rotated || !large) return sweep;
  }
  return 30;
}

}  // namespace

void JacobianSvd::compute(const Matrix6Xd& J) {
  detail::check_out_columns("JacobianSvd::compute", "J", J.cols(), G.rows());
  // start from the previous U (warm) or the eigenvectors of J J' (cold) ...
  if (!(warm && warm_start)) {
    M.noalias() = J * J.transpose();
    eig.compute(M);
    U = eig.eigenvectors();
  }
  const int n = static_cast<int>(G.rows());
  GU.topRows(n).noalias() = J.transpose() * U;
  GU.bottomRows<6>() = U;
  // ... and rotate pairs of columns of G (and U) until they are orthogonal
  sweeps = n == 7 ? jacobi_sweeps<7>(GU.data(), n) : jacobi_sweeps<Eigen::Dynamic>(GU.data(), n);
  G = GU.topRows(n);
  U = GU.bottomRows<6>();
  sigma2 = G.colwise().squaredNorm().transpose();
  warm = true;
}

ControllerData::ControllerData(const Model& model)
    : model_id(model.id()),
      svd(model.num_q()),
      n(Eigen::VectorXd::Zero(model.num_q())),
      n_previous(Eigen::VectorXd::Zero(model.num_q())),
      y(Eigen::VectorXd::Zero(model.num_q())) {}

namespace {

// w_i = prod_{j != i} r_j by prefix/suffix products (no division, exact at zeros)
Vector6d products_of_others(const Vector6d& r) {
  Vector6d prefix, suffix;
  prefix(0) = 1.0;
  for (int i = 1; i < 6; ++i) prefix(i) = prefix(i - 1) * r(i - 1);
  suffix(5) = 1.0;
  for (int i = 4; i >= 0; --i) suffix(i) = suffix(i + 1) * r(i + 1);
  return prefix.cwiseProduct(suffix);
}

// out = G diag(w) U' x
void spectral_product(const JacobianSvd& svd, const Vector6d& w, const Vector6d& x,
                      Eigen::Ref<Eigen::VectorXd> out) {
  const Vector6d g = (svd.U.transpose() * x).cwiseProduct(w);
  out.noalias() = svd.G * g;
}

// n_i = (-1)^i det(J without column i), 0-based (the cofactor null vector)
void cofactor_null_vector(const Matrix6Xd& J, Matrix6d& minor, Eigen::Ref<Eigen::VectorXd> n) {
  const Eigen::Index cols = J.cols();
  for (Eigen::Index i = 0; i < cols; ++i) {
    minor.leftCols(i) = J.leftCols(i);
    minor.rightCols(cols - 1 - i) = J.rightCols(cols - 1 - i);
    n(i) = (i % 2 == 0 ? 1.0 : -1.0) * minor.determinant();
  }
}

// the unit vector orthogonal to the columns G_i (sigma_i > 0) of the SVD: one
// Gram-Schmidt pass of `previous` (the last null vector, which a tick moves
// little) if at least half of it survives; else Gram-Schmidt, twice, of the
// unit vector e_k least in their span
void orthogonal_complement(const JacobianSvd& svd, const Eigen::VectorXd* previous,
                           Eigen::Ref<Eigen::VectorXd> n) {
  // directions with sigma_j < 1e-15 sigma_max are round-off, i.e. null directions
  // (at an exact singularity sigma_j^2 can be subnormal and 1/sigma_j^2 infinite)
  const Vector6d& lambda = svd.sigma2;
  const double floor = 1e-30 * lambda.maxCoeff();
  Vector6d inv = Vector6d::Zero();
  for (int j = 0; j < 6; ++j)
    if (lambda(j) > floor) inv(j) = 1.0 / lambda(j);
  auto project_out = [&] {
    const Vector6d proj = (svd.G.transpose() * n).cwiseProduct(inv);
    n.noalias() -= svd.G * proj;
  };
  if (previous) {
    n = *previous;
    project_out();
    const double norm2 = n.squaredNorm();
    if (norm2 >= 0.25) {
      n /= std::sqrt(norm2);
      return;
    }
  }
  Eigen::Index k = 0;
  double least = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n.size(); ++i) {
    const double in_span = svd.G.row(i).cwiseAbs2().dot(inv.transpose());
    if (in_span < least) least = in_span, k = i;
  }
  n.setZero();
  n(k) = 1.0;
  project_out();
  project_out();
  n.normalize();
}

// a positive option: at least the smallest normal double (a subnormal's reciprocal overflows)
bool positive(double x) { return std::isfinite(x) && x >= DBL_MIN; }

bool options_ok(const ControllerOptions& o) {
  return static_cast<unsigned>(o.law) <= static_cast<unsigned>(ControlLaw::DampedLeastSquares) &&
         static_cast<unsigned>(o.sigma_rule) <= static_cast<unsigned>(SigmaRule::Literal) &&
         static_cast<unsigned>(o.null_vector) <= static_cast<unsigned>(NullVectorRule::Cofactor) &&
         positive(o.epsilon) && (o.d_ref == 0.0 || positive(o.d_ref)) &&
         positive(o.dls_sigma_threshold) && positive(o.dls_lambda_max);
}

// the last guard of every law: rates that are not finite become zero, NonFiniteRates
ControlStatus finite_rates(ControlStatus st, Eigen::Ref<Eigen::VectorXd> qd) {
  if (!qd.allFinite()) {
    qd.setZero();
    if (st.ok()) st.code = ControlCode::NonFiniteRates;
  }
  return st;
}

bool command_ok(const Command& c) {
  return c.S.allFinite() && std::isfinite(c.l) && c.l >= 0.0 && std::abs(c.S.norm() - 1.0) <= 1e-9;
}

}  // namespace

std::string check_controller_options(const ControllerOptions& o) {
  if (options_ok(o)) return {};
  std::ostringstream os;
  os.precision(17);
  const auto bad = [&](const char* field, double v, const char* rule) {
    os << "controller." << field << " = " << v << ": must be " << rule;
    return os.str();
  };
  if (static_cast<unsigned>(o.law) > static_cast<unsigned>(ControlLaw::DampedLeastSquares))
    return bad("law", static_cast<int>(o.law), "one of the five ControlLaw values");
  if (static_cast<unsigned>(o.sigma_rule) > static_cast<unsigned>(SigmaRule::Literal))
    return bad("sigma_rule", static_cast<int>(o.sigma_rule), "one of the SigmaRule values");
  if (static_cast<unsigned>(o.null_vector) > static_cast<unsigned>(NullVectorRule::Cofactor))
    return bad("null_vector", static_cast<int>(o.null_vector), "one of the NullVectorRule values");
  const std::string pos = "finite and positive (>= " + [] {
    std::ostringstream m;
    m.precision(17);
    m << DBL_MIN;
    return m.str();
  }() + ")";
  if (!positive(o.epsilon)) return bad("epsilon", o.epsilon, pos.c_str());
  if (!(o.d_ref == 0.0 || positive(o.d_ref)))
    return bad("d_ref", o.d_ref, ("0 (no scaling) or " + pos).c_str());
  if (!positive(o.dls_sigma_threshold))
    return bad("dls_sigma_threshold", o.dls_sigma_threshold, pos.c_str());
  return bad("dls_lambda_max", o.dls_lambda_max, pos.c_str());
}

void adjugate_product(const JacobianSvd& svd, const Vector6d& x, double d_ref,
                      Eigen::Ref<Eigen::VectorXd> out) {
  if (out.size() != svd.G.rows())
    detail::fail_entries("adjugate_product", "out", out.size(), svd.G.rows(), "joint");
  const Vector6d& lambda = svd.sigma2;
  const double s = d_ref > 0.0 ? std::pow(d_ref, 1.0 / 6.0) : lambda.maxCoeff();
  if (!(s > 0.0)) {
    out.setZero();
    return;
  }
  // prod_{j != i} lambda_j = s^5 prod (lambda_j / s); with d_ref = s^6 divide by it
  const double factor = d_ref > 0.0 ? 1.0 / s : s * s * s * s * s;
  spectral_product(svd, products_of_others(lambda / s) * factor, x, out);
}

namespace {

// the laws after the checks, from data.J_GJ and the base coupling in data
ControlStatus controller_step(const Model& model, Data& data, ControllerData& cd,
                              const Command& command, const ControllerOptions& opt,
                              Eigen::Ref<Eigen::VectorXd> qd);

// bad arguments, options or command, or a law undefined for the model: the status, else Ok
ControlCode check(const Model& model, const Data& data, const ControllerData& cd,
                  const Command& command, const ControllerOptions& opt, Eigen::Index qd_size) {
  const int n = model.num_q();
  if (data.model_id != model.id() || cd.model_id != model.id() || qd_size != n ||
      cd.n.size() != n || opt.endpoint < 0 || opt.endpoint >= model.num_endpoints())
    return ControlCode::BadArgument;
  if (!options_ok(opt)) return ControlCode::BadOptions;
  if (!command_ok(command)) return ControlCode::BadCommand;
  const bool null_space_law =
      opt.law == ControlLaw::NullSpace || opt.law == ControlLaw::ScNullSpace;
  if (n < 6 || (null_space_law && n != 7)) return ControlCode::NotRedundant;
  return ControlCode::Ok;
}

}  // namespace

ControlStatus joint_rates(const Model& model, Data& data, ControllerData& cd, const State& state,
                          const Command& command, const ControllerOptions& opt,
                          Eigen::Ref<Eigen::VectorXd> qd) {
  ControlStatus st;
  if (qd.size() == model.num_q()) qd.setZero();
  st.code = check(model, data, cd, command, opt, qd.size());
  if (st.ok() && (state.q.size() != model.num_q() || state.qd.size() != model.num_q()))
    st.code = ControlCode::BadArgument;
  if (!st.ok()) return st;
  generalized_jacobian(model, data, state, opt.endpoint);
  return finite_rates(controller_step(model, data, cd, command, opt, qd), qd);
}

ControlStatus joint_rates_from_jacobian(const Model& model, Data& data, ControllerData& cd,
                                        const Command& command, const ControllerOptions& opt,
                                        Eigen::Ref<Eigen::VectorXd> qd) {
  ControlStatus st;
  if (qd.size() == model.num_q()) qd.setZero();
  st.code = check(model, data, cd, command, opt, qd.size());
  if (!st.ok()) return st;
  return finite_rates(controller_step(model, data, cd, command, opt, qd), qd);
}

namespace {

ControlStatus controller_step(const Model& model, Data& data, ControllerData& cd,
                              const Command& command, const ControllerOptions& opt,
                              Eigen::Ref<Eigen::VectorXd> qd) {
  ControlStatus st;
  // a non-finite state (q, base pose) gives a non-finite J_GJ: refuse it before the
  // SVD, so that neither the rates nor the warm start see a NaN
  const Matrix6Xd& J = data.J_GJ;
  if (!J.allFinite()) {
    st.code = ControlCode::BadState;
    return st;
  }
  // the SVD of J_GJ; det = prod sigma^2 formed from sigma^2 / sigma_max^2
  cd.svd.compute(J);
  const Vector6d& lambda = cd.svd.sigma2;
  const double lmax = lambda.maxCoeff();
  st.sigma_min = std::sqrt(lambda.minCoeff());
  st.det_JJt = lmax > 0.0 ? lmax * lmax * lmax * lmax * lmax * lmax * (lambda / lmax).prod() : 0.0;
  const bool singular = !(lambda.minCoeff() > 1e-28 * lmax);
  const Vector6d xd = command.l * command.S;

  // Eq. (6) with gamma = 0, and damped least squares with variable damping
  if (opt.law == ControlLaw::Pseudoinverse || opt.law == ControlLaw::DampedLeastSquares) {
    if (opt.law == ControlLaw::Pseudoinverse && singular) {
      st.code = ControlCode::SingularJacobian;
      return st;
    }
    const double ratio = st.sigma_min / opt.dls_sigma_threshold;
    if (opt.law == ControlLaw::DampedLeastSquares && ratio < 1.0)
      st.lambda2 = (1.0 - ratio * ratio) * opt.dls_lambda_max * opt.dls_lambda_max;
    Vector6d w;
    for (int i = 0; i < 6; ++i) {
      const double den = lambda(i) + st.lambda2;
      w(i) = den > 0.0 ? 1.0 / den : 0.0;
    }
    spectral_product(cd.svd, w, xd, qd);
    return st;
  }

  // Eq. (14): l J' adj(J J') S
  if (opt.law == ControlLaw::ScPseudoinverse) {
    adjugate_product(cd.svd, command.S, opt.d_ref, qd);
    qd *= command.l;
    return st;
  }

  // null vector of J_GJ: cofactors, normalised for the unit rule; along a
  // trajectory, or at rank < 6, the unit vector orthogonal to the six right
  // singular vectors G_i (sign continuity makes the two the same)
  if (opt.null_vector == NullVectorRule::Cofactor || !cd.has_previous_n)
    cofactor_null_vector(J, cd.minor, cd.n);
  if (opt.null_vector == NullVectorRule::UnitContinuous) {
    const double norm = cd.n.norm();
    if (!cd.has_previous_n && norm > 1e-150 && !singular)
      cd.n /= norm;
    else
      orthogonal_complement(cd.svd, cd.has_previous_n ? &cd.n_previous : nullptr, cd.n);
    if (cd.has_previous_n && cd.n.dot(cd.n_previous) < 0.0) cd.n = -cd.n;
    cd.n_previous = cd.n;
    cd.has_previous_n = true;
  }
  // c = Ht_wphi n (Eq. 2 terms from the base coupling of generalized_jacobian)
  if (!model.free_base()) data.Ht_wphi.setZero();
  cd.c.noalias() = data.Ht_wphi * cd.n;
  st.cTc = cd.c.squaredNorm();

  // Eq. (9): (I - n c+ Ht_wphi) J+ xd
  if (opt.law == ControlLaw::NullSpace) {
    if (singular) {
      st.code = ControlCode::SingularJacobian;
      return st;
    }
    if (st.cTc == 0.0) {
      st.code = ControlCode::VanishingC;
      return st;
    }
    spectral_product(cd.svd, lambda.cwiseInverse(), xd, cd.y);
    const double gamma = -cd.c.dot(data.Ht_wphi * cd.y) / st.cTc;
    qd = cd.y + gamma * cd.n;
    return st;
  }

  // Eq. (13): l (I - sigma_c n c' Ht_wphi) J' adj(J J') S
  double sigma_c;
  if (opt.sigma_rule == SigmaRule::InverseClamped) {
    st.sigma_saturated = !(st.cTc > opt.epsilon);
    sigma_c = 1.0 / std::max(st.cTc, opt.epsilon);
  } else {
    if (st.cTc == 0.0) {
      st.code = ControlCode::VanishingC;
      return st;
    }
    st.sigma_saturated = !(1.0 / st.cTc > opt.epsilon);
    sigma_c = st.sigma_saturated ? opt.epsilon : 1.0 / st.cTc;
  }
  adjugate_product(cd.svd, command.S, opt.d_ref, cd.y);
  cd.y *= command.l;
  qd = cd.y - (sigma_c * cd.c.dot(data.Ht_wphi * cd.y)) * cd.n;
  return st;
}

}  // namespace

}  // namespace spacedyn
