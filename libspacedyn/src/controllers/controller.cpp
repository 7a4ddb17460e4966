// The six teleoperation laws on the task Jacobian J_t = T J_GJ (m x n). Every law but the
// non-redundant one works in the SVD J_t = U diag(sigma) V', G = J_t' U = V diag(sigma):
// qd = G diag(w_i) U' x with w_i = 1/sigma_i^2 (pseudoinverse),
// 1/(sigma_i^2 + lambda^2) (DLS) or prod_{j != i} sigma_j^2 (adjugate); the null-space laws
// add a motion in the null space of J_t; ScAdjugate is Cramer's rule, adj(J_t) x.
#include "spacedyn/controllers/controller.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "../checks.hpp"
#include "../passes.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/generalized_jacobian.hpp"

namespace spacedyn {

namespace {
constexpr ControlLaw kLaws[] = {ControlLaw::Pseudoinverse,      ControlLaw::NullSpace,
                                ControlLaw::ScPseudoinverse,    ControlLaw::ScNullSpace,
                                ControlLaw::DampedLeastSquares, ControlLaw::ScAdjugate};
constexpr const char* kLawNames[] = {"pinv", "nsm", "sc_pinv", "sc_nsm", "dls", "sc_adj"};
constexpr int kNumLaws = 6;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr const char* kDirections[] = {"x", "y", "z", "rx", "ry", "rz"};
}  // namespace

const char* law_name(ControlLaw law) {
  for (int i = 0; i < kNumLaws; ++i)
    if (law == kLaws[i]) return kLawNames[i];
  return "?";
}

bool law_from_name(const std::string& name, ControlLaw& law) {
  for (int i = 0; i < kNumLaws; ++i)
    if (name == kLawNames[i]) {
      law = kLaws[i];
      return true;
    }
  return false;
}

const char* law_names() { return "pinv, nsm, sc_pinv, sc_nsm, dls, sc_adj"; }

TaskMatrix task_from_directions(const std::string& list) {
  TaskMatrix T(0, 6);
  bool used[6] = {};
  std::size_t begin = 0;
  int m = 0;
  const auto fail = [&](const std::string& why) -> void {
    throw InputError("task " + detail::quoted(list) + ": " + why +
                     " (a comma list of x, y, z, rx, ry, rz, each at most once)");
  };
  while (true) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    int k = 0;
    while (k < 6 && item != kDirections[k]) ++k;
    if (item.empty()) fail("an empty item");
    if (k == 6) fail(detail::quoted(item) + " is not a direction");
    if (used[k]) fail(detail::quoted(item) + " is given twice");
    used[k] = true;
    T.conservativeResize(m + 1, 6);
    T.row(m++) = Vector6d::Unit(k).transpose();
    if (end == list.size()) break;
    begin = end + 1;
  }
  return T;
}

template <int MaxM>
BasicJacobianSvd<MaxM>::BasicJacobianSvd(int n)
    : G(Eigen::Matrix<double, Eigen::Dynamic, MaxM>::Zero(n, MaxM)),
      GU(Eigen::Matrix<double, Eigen::Dynamic, MaxM>::Zero(n + MaxM, MaxM)) {}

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

// The same rotations for any task (m <= max_m rows), one pair at a time in row-cyclic order,
// on the first m columns of GU ((n + max_m) x max_m; rows n .. n + m - 1 hold U).
int jacobi_sweeps_cyclic(double* GU, int n, int m, int max_m) {
  const int stride = n + max_m, rows = n + m;
  double* col[kMaxTaskRows];
  for (int i = 0; i < m; ++i) col[i] = GU + i * stride;
  for (int sweep = 1; sweep <= 30; ++sweep) {
    double norm2[kMaxTaskRows];
    for (int i = 0; i < m; ++i)
      norm2[i] = Eigen::Map<const Eigen::VectorXd>(col[i], n).squaredNorm();
    bool rotated = false, large = false;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        const double g = Eigen::Map<const Eigen::VectorXd>(col[i], n).dot(
            Eigen::Map<const Eigen::VectorXd>(col[j], n));
        const double a = norm2[i], b = norm2[j];
        if (!(g * g > 1e-30 * a * b)) continue;
        rotated = true;
        large = large || g * g >= 1e-18 * a * b;
        const double d = b - a, r = std::sqrt(d * d + 4.0 * g * g), p = std::abs(d) + r;
        const double inv_q = 1.0 / std::sqrt(p * p + 4.0 * g * g), sign = d >= 0.0 ? 2.0 : -2.0;
        const double c = p * inv_q, sn = sign * g * inv_q, tg = sign * g * g / p;
        norm2[i] = a - tg;
        norm2[j] = b + tg;
        for (int k = 0; k < rows; ++k) {
          const double x = col[i][k], y = col[j][k];
          col[i][k] = c * x - sn * y;
          col[j][k] = sn * x + c * y;
        }
      }
    if (!rotated || !large) return sweep;
  }
  return 30;
}

}  // namespace

template <int MaxM>
void BasicJacobianSvd<MaxM>::compute(const Rows& J, int rows) {
  const char* const name = MaxM == 6 ? "JacobianSvd::compute" : "StackedJacobianSvd::compute";
  detail::check_out_columns(name, "J", J.cols(), G.rows());
  if (rows < 1 || rows > MaxM)
    throw InputError(std::string(name) + ": m = " + std::to_string(rows) + ": must be 1 to " +
                     std::to_string(MaxM));
  if (rows != m) warm = false;  // U is of another size
  m = rows;
  const int n = static_cast<int>(G.rows());
  if constexpr (MaxM == 6) {
    if (m == 6) {
      // the full twist: start from the previous U (warm) or the eigenvectors of J J' (cold) ...
      if (!(warm && warm_start)) {
        M.noalias() = J * J.transpose();
        eig.compute(M);
        U = eig.eigenvectors();
      }
      GU.topRows(n).noalias() = J.transpose() * U;
      GU.template bottomRows<6>() = U;
      // ... and rotate pairs of columns of G (and U) until they are orthogonal
      sweeps =
          n == 7 ? jacobi_sweeps<7>(GU.data(), n) : jacobi_sweeps<Eigen::Dynamic>(GU.data(), n);
      G = GU.topRows(n);
      U = GU.template bottomRows<6>();
      sigma2 = G.colwise().squaredNorm().transpose();
      warm = true;
      return;
    }
  }
  // any other task: from the previous U or the identity, rotate the first m columns of
  // [J' U; U]
  if (!(warm && warm_start)) {
    U.setZero();
    U.topLeftCorner(m, m).setIdentity();
  }
  GU.setZero();
  GU.topLeftCorner(n, m).noalias() = J.topRows(m).transpose() * U.topLeftCorner(m, m);
  GU.block(n, 0, m, m) = U.topLeftCorner(m, m);
  sweeps = jacobi_sweeps_cyclic(GU.data(), n, m, MaxM);
  G = GU.topRows(n);
  U.topLeftCorner(m, m) = GU.block(n, 0, m, m);
  sigma2 = G.colwise().squaredNorm().transpose();
  warm = true;
}

template struct BasicJacobianSvd<6>;
template struct BasicJacobianSvd<12>;

ControllerData::ControllerData(const Model& model)
    : model_id(model.id()),
      svd(model.num_q()),
      svd_stacked(model.num_q()),
      n(Eigen::VectorXd::Zero(model.num_q())),
      n_previous(Eigen::VectorXd::Zero(model.num_q())),
      y(Eigen::VectorXd::Zero(model.num_q())),
      w(Eigen::VectorXd::Zero(model.num_q())),
      J_t(Matrix6Xd::Zero(6, model.num_q())),
      J_k(Matrix6Xd::Zero(6, model.num_q())),
      J_stacked(StackedJacobianSvd::Rows::Zero(12, model.num_q())),
      N(Eigen::MatrixXd::Zero(model.num_q(), model.num_q())),
      C(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.num_q())),
      rate_limit(Eigen::VectorXd::Constant(model.num_q(), kInfinity)),
      lower(Eigen::VectorXd::Constant(model.num_q(), -kInfinity)),
      upper(Eigen::VectorXd::Constant(model.num_q(), kInfinity)) {
  // a joint's velocity limit bounds its coordinate's rate through the mimic multiplier
  for (int i = 1; i <= model.num_links(); ++i) {
    const std::optional<JointLimits>& limits = model.joint_limits(i);
    const double multiplier = std::abs(model.joint_multiplier(i));
    if (limits && model.joint_multiplier(i) != 0.0) {
      // lower <= a q_k + b <= upper on the coordinate q_k of joint i = a q_k + b
      const double a = model.joint_multiplier(i), b = model.joint_offset(i);
      const double l = (limits->lower - b) / a, u = (limits->upper - b) / a;
      const int k = model.joint_coordinate(i);
      lower(k) = std::max(lower(k), std::min(l, u));
      upper(k) = std::min(upper(k), std::max(l, u));
      has_position_limits = true;
    }
    if (!limits || !(limits->velocity >= 0.0) || multiplier == 0.0) continue;
    double& bound = rate_limit(model.joint_coordinate(i));
    bound = std::min(bound, limits->velocity / multiplier);
    has_rate_limits = true;
  }
}

namespace {

// w_i = prod_{j != i} r_j by prefix/suffix products (no division, exact at zeros)
template <int M>
Eigen::Matrix<double, M, 1> products_of_others(const Eigen::Matrix<double, M, 1>& r) {
  Eigen::Matrix<double, M, 1> prefix, suffix;
  prefix(0) = 1.0;
  for (int i = 1; i < M; ++i) prefix(i) = prefix(i - 1) * r(i - 1);
  suffix(M - 1) = 1.0;
  for (int i = M - 2; i >= 0; --i) suffix(i) = suffix(i + 1) * r(i + 1);
  return prefix.cwiseProduct(suffix);
}

// x^k, k >= 0, multiplied from the left as 1 * x * x * ... * x
double power(double x, int k) {
  double p = 1.0;
  for (int i = 0; i < k; ++i) p *= x;
  return p;
}

// out = G diag(w) U' x (the entries beyond m of U, G and x are zero)
template <int M>
void spectral_product(const BasicJacobianSvd<M>& svd, const Eigen::Matrix<double, M, 1>& w,
                      const Eigen::Matrix<double, M, 1>& x, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Matrix<double, M, 1> g = (svd.U.transpose() * x).cwiseProduct(w);
  out.noalias() = svd.G * g;
}

// square matrices of the task's size without allocation
template <int M>
using TaskSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, M, M>;

// det(J with its column i (m x m: the first m rows and columns) replaced by x, or removed
// when J has m + 1 columns): the cofactor forms of the null vector and of adj(J) x
template <int M, typename Minor>
double column_minor(const Eigen::Matrix<double, M, Eigen::Dynamic>& J, int m, int i,
                    const Eigen::Matrix<double, M, 1>* x, Minor& minor) {
  const int cols = static_cast<int>(J.cols());
  if (x) {
    minor = J.topRows(m);
    minor.col(i) = x->head(m);
  } else {
    minor.leftCols(i) = J.topLeftCorner(m, i);
    minor.rightCols(cols - 1 - i) = J.topRightCorner(m, cols - 1 - i);
  }
  return minor.determinant();
}

// n_i = (-1)^i det(J without column i), 0-based (the cofactor null vector of m x (m + 1) J);
// `minor` is the scratch of the full size m = M
template <int M>
void cofactor_null_vector(const Eigen::Matrix<double, M, Eigen::Dynamic>& J, int m,
                          Eigen::Matrix<double, M, M>& minor, Eigen::Ref<Eigen::VectorXd> n) {
  TaskSquare<M> small(m, m);
  for (Eigen::Index i = 0; i < J.cols(); ++i) {
    const int k = static_cast<int>(i);
    const double d = m == M ? column_minor<M>(J, M, k, nullptr, minor)
                            : column_minor<M>(J, m, k, nullptr, small);
    n(i) = (i % 2 == 0 ? 1.0 : -1.0) * d;
  }
}

// (adj(J) x)_i = det(J with column i replaced by x) (Cramer's rule, J m x m): exact at every
// rank, J adj(J) x = det(J) x
template <int M>
void adjugate_solve(const Eigen::Matrix<double, M, Eigen::Dynamic>& J, int m,
                    const Eigen::Matrix<double, M, 1>& x, Eigen::Matrix<double, M, M>& minor,
                    Eigen::Ref<Eigen::VectorXd> out) {
  TaskSquare<M> small(m, m);
  for (int i = 0; i < m; ++i)
    out(i) = m == M ? column_minor<M>(J, M, i, &x, minor) : column_minor<M>(J, m, i, &x, small);
}

// 1 / sigma_i^2 of the directions the SVD resolves, 0 for round-off and the entries beyond m
// (at an exact singularity sigma_j^2 can be subnormal and 1/sigma_j^2 infinite)
template <int M>
Eigen::Matrix<double, M, 1> resolved_inverse(const BasicJacobianSvd<M>& svd) {
  const Eigen::Matrix<double, M, 1>& lambda = svd.sigma2;
  const double floor = 1e-30 * lambda.maxCoeff();
  Eigen::Matrix<double, M, 1> inv = Eigen::Matrix<double, M, 1>::Zero();
  for (int j = 0; j < M; ++j)
    if (lambda(j) > floor) inv(j) = 1.0 / lambda(j);
  return inv;
}

// the unit vector orthogonal to the columns G_i (sigma_i > 0) of the SVD: one
// Gram-Schmidt pass of `previous` (the last null vector, which a tick moves
// little) if at least half of it survives; else Gram-Schmidt, twice, of the
// unit vector e_k least in their span
template <int M>
void orthogonal_complement(const BasicJacobianSvd<M>& svd, const Eigen::VectorXd* previous,
                           Eigen::Ref<Eigen::VectorXd> n) {
  const Eigen::Matrix<double, M, 1> inv = resolved_inverse(svd);
  auto project_out = [&] {
    const Eigen::Matrix<double, M, 1> proj = (svd.G.transpose() * n).cwiseProduct(inv);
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

// an orthonormal basis of the null space of J (its first r columns of N, r = n - m): pivoted
// Gram-Schmidt of the unit vectors e_k, each time the one with the largest part outside
// span(G) and the columns found so far, projected out twice. The laws depend on the null space
// only, not on the basis chosen.
template <int M>
void null_space_basis(const BasicJacobianSvd<M>& svd, int r, Eigen::MatrixXd& N) {
  const Eigen::Matrix<double, M, 1> inv = resolved_inverse(svd);
  const Eigen::Index n = N.rows();
  for (int j = 0; j < r; ++j) {
    Eigen::Index k = 0;
    double most = -1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double outside =
          1.0 - svd.G.row(i).cwiseAbs2().dot(inv.transpose()) - N.row(i).head(j).squaredNorm();
      if (outside > most) most = outside, k = i;
    }
    auto v = N.col(j);
    v.setZero();
    v(k) = 1.0;
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::Matrix<double, M, 1> proj = (svd.G.transpose() * v).cwiseProduct(inv);
      v.noalias() -= svd.G * proj;
      for (int i = 0; i < j; ++i) v -= N.col(i).dot(v) * N.col(i);
    }
    v.normalize();
  }
}

// det(J J') = prod sigma_i^2, formed from sigma^2 / sigma_max^2 (no overflow on the way)
template <int M>
double svd_determinant(const BasicJacobianSvd<M>& svd) {
  const Eigen::Matrix<double, M, 1>& lambda = svd.sigma2;
  const double lmax = lambda.maxCoeff();
  if (!(lmax > 0.0)) return 0.0;
  const int m = svd.m;
  if constexpr (M == 6) {
    if (m == 6) return lmax * lmax * lmax * lmax * lmax * lmax * (lambda / lmax).prod();
  }
  return power(lmax, m) * (lambda.head(m) / lmax).prod();
}

// a positive option: at least the smallest normal double (a subnormal's reciprocal overflows)
bool positive(double x) { return std::isfinite(x) && x >= DBL_MIN; }

const Matrix6d kIdentity6 = Matrix6d::Identity();

bool is_all_six(const TaskMatrix& T) {
  return T.rows() == 6 && std::memcmp(T.data(), kIdentity6.data(), sizeof(Matrix6d)) == 0;
}

// a task matrix of 1 to 6 finite rows of full row rank: det(T T') >= 1e-18 prod |T_i|^2
// (Hadamard's ratio, 1 for orthogonal rows)
bool task_ok(const TaskMatrix& T) {
  if (is_all_six(T)) return true;
  if (T.rows() < 1 || T.rows() > 6 || !T.allFinite()) return false;
  const TaskSquare<6> TTt = T * T.transpose();
  double scale = 1.0;
  for (Eigen::Index i = 0; i < T.rows(); ++i) scale *= TTt(i, i);
  return scale > 0.0 && TTt.determinant() >= 1e-18 * scale;
}

// the stacked end points: 0 to kMaxStackedEndpoints, distinct, each a valid task, at most
// kMaxTaskRows rows in all
bool stacked_ok(const ControllerOptions& o) {
  if (o.num_stacked < 0 || o.num_stacked > kMaxStackedEndpoints) return false;
  Eigen::Index rows = o.task.rows();
  for (int k = 0; k < o.num_stacked; ++k) {
    const StackedEndpoint& e = o.stacked[static_cast<std::size_t>(k)];
    if (!task_ok(e.task) || e.endpoint == o.endpoint) return false;
    for (int j = 0; j < k; ++j)
      if (o.stacked[static_cast<std::size_t>(j)].endpoint == e.endpoint) return false;
    rows += e.task.rows();
  }
  return rows <= kMaxTaskRows;
}

// rows of the (stacked) task
int task_rows(const ControllerOptions& o) {
  Eigen::Index rows = o.task.rows();
  for (int k = 0; k < o.num_stacked; ++k)
    rows += o.stacked[static_cast<std::size_t>(k)].task.rows();
  return static_cast<int>(rows);
}

bool options_ok(const ControllerOptions& o) {
  return static_cast<unsigned>(o.law) <= static_cast<unsigned>(ControlLaw::ScAdjugate) &&
         static_cast<unsigned>(o.sigma_rule) <= static_cast<unsigned>(SigmaRule::Literal) &&
         static_cast<unsigned>(o.null_vector) <= static_cast<unsigned>(NullVectorRule::Cofactor) &&
         positive(o.epsilon) && (o.d_ref == 0.0 || positive(std::abs(o.d_ref))) &&
         positive(o.dls_sigma_threshold) && positive(o.dls_lambda_max) &&
         !std::isnan(o.max_joint_rate) && o.max_joint_rate >= DBL_MIN && task_ok(o.task) &&
         stacked_ok(o);
}

// the last guard of every law: rates that are not finite become zero, NonFiniteRates
ControlStatus finite_rates(ControlStatus st, Eigen::Ref<Eigen::VectorXd> qd) {
  if (!qd.allFinite()) {
    qd.setZero();
    if (st.ok()) st.code = ControlCode::NonFiniteRates;
  }
  return st;
}

bool unit(const Vector6d& S) { return S.allFinite() && std::abs(S.norm() - 1.0) <= 1e-9; }

bool command_ok(const Command& c, const ControllerOptions& o) {
  for (int k = 0; k < o.num_stacked; ++k) {
    const Vector6d& S = c.S_stacked[static_cast<std::size_t>(k)];
    if (!(unit(S) || (S.array() == 0.0).all())) return false;
  }
  return std::isfinite(c.l) && c.l >= 0.0 && unit(c.S);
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
  if (static_cast<unsigned>(o.law) > static_cast<unsigned>(ControlLaw::ScAdjugate))
    return bad("law", static_cast<int>(o.law), "one of the six ControlLaw values");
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
  if (!(o.d_ref == 0.0 || positive(std::abs(o.d_ref))))
    return bad("d_ref", o.d_ref,
               "0 (no scaling) or finite with |d_ref| >= 2.2250738585072014e-308");
  if (!positive(o.dls_sigma_threshold))
    return bad("dls_sigma_threshold", o.dls_sigma_threshold, pos.c_str());
  if (!positive(o.dls_lambda_max)) return bad("dls_lambda_max", o.dls_lambda_max, pos.c_str());
  if (std::isnan(o.max_joint_rate) || !(o.max_joint_rate >= DBL_MIN))
    return bad("max_joint_rate", o.max_joint_rate,
               "positive (>= 2.2250738585072014e-308), or infinite (no limit)");
  if (!task_ok(o.task)) {
    os << "controller.task (" << o.task.rows()
       << " rows): must have 1 to 6 finite rows of full row rank (det(T T') >= 1e-18 times the "
          "product of the squared row norms)";
    return os.str();
  }
  if (o.num_stacked < 0 || o.num_stacked > kMaxStackedEndpoints)
    return bad("num_stacked", o.num_stacked, "0 to 3");
  for (int k = 0; k < o.num_stacked; ++k) {
    const StackedEndpoint& e = o.stacked[static_cast<std::size_t>(k)];
    os << "controller.stacked[" << k << "] (end point " << e.endpoint << "): ";
    if (!task_ok(e.task)) {
      os << "its task (" << e.task.rows() << " rows) must have 1 to 6 finite rows of full row rank";
      return os.str();
    }
    bool repeated = e.endpoint == o.endpoint;
    for (int j = 0; j < k; ++j)
      repeated = repeated || o.stacked[static_cast<std::size_t>(j)].endpoint == e.endpoint;
    if (repeated) {
      os << "the end point is already in the task (each end point at most once)";
      return os.str();
    }
    os.str("");
  }
  os << "controller.task and controller.stacked: " << task_rows(o) << " rows in all, at most "
     << kMaxTaskRows;
  return os.str();
}
namespace {

// J' adj(J J') x from the SVD of J (adjugate_product, for either SVD size)
template <int M>
void adjugate_product_of(const BasicJacobianSvd<M>& svd, const Eigen::Matrix<double, M, 1>& x,
                         double d_ref, Eigen::Ref<Eigen::VectorXd> out) {
  using Vec = Eigen::Matrix<double, M, 1>;
  const int m = svd.m;
  const Vec& lambda = svd.sigma2;
  const double s = d_ref != 0.0 ? (m == 6 ? std::pow(std::abs(d_ref), 1.0 / 6.0)
                                          : std::pow(std::abs(d_ref), 1.0 / m))
                                : lambda.maxCoeff();
  if (!(s > 0.0)) {
    out.setZero();
    return;
  }
  // prod_{j != i} lambda_j = s^(m-1) prod (lambda_j / s); with |d_ref| = s^m divide by it
  const double sign = d_ref < 0.0 ? -1.0 : 1.0;
  if constexpr (M == 6) {
    if (m == 6) {
      const double factor = d_ref != 0.0 ? sign / s : s * s * s * s * s;
      spectral_product(svd, Vec(products_of_others<M>(lambda / s) * factor), x, out);
      return;
    }
  }
  const double factor = d_ref != 0.0 ? sign / s : power(s, m - 1);
  Vec r = lambda / s;
  for (int i = m; i < M; ++i) r(i) = 1.0;  // neutral in the products
  spectral_product(svd, Vec(products_of_others<M>(r) * factor), x, out);
}

}  // namespace

void adjugate_product(const JacobianSvd& svd, const Vector6d& x, double d_ref,
                      Eigen::Ref<Eigen::VectorXd> out) {
  if (out.size() != svd.G.rows())
    detail::fail_entries("adjugate_product", "out", out.size(), svd.G.rows(), "joint");
  adjugate_product_of(svd, x, d_ref, out);
}

namespace {

// the stacked end points exist in the model
bool stacked_in_model(const Model& model, const ControllerOptions& opt) {
  for (int k = 0; k < opt.num_stacked; ++k) {
    const int e = opt.stacked[static_cast<std::size_t>(k)].endpoint;
    if (e < 0 || e >= model.num_endpoints()) return false;
  }
  return true;
}

// The task Jacobian J_t = [T J_GJ(e_0); T_1 J_GJ(e_1); ...] into J_t (first m rows, m <= M)
// from the J_GJ of opt.endpoint in data and the base coupling its call left there.
template <int M>
const Eigen::Matrix<double, M, Eigen::Dynamic>& task_jacobian(
    const Model& model, Data& data, ControllerData& cd, const ControllerOptions& opt,
    Eigen::Matrix<double, M, Eigen::Dynamic>& J_t) {
  Eigen::Index row = opt.task.rows();
  J_t.topRows(row).noalias() = opt.task * data.J_GJ;
  for (int k = 0; k < opt.num_stacked; ++k) {
    const StackedEndpoint& e = opt.stacked[static_cast<std::size_t>(k)];
    detail::generalized_jacobian_again(model, data, e.endpoint, cd.J_k);
    J_t.middleRows(row, e.task.rows()).noalias() = e.task * cd.J_k;
    row += e.task.rows();
  }
  return J_t;
}

// The task vector S_t = [T S; T_1 S_1; ...] (first m entries, zero beyond)
template <int M>
Eigen::Matrix<double, M, 1> task_vector(const Command& c, const ControllerOptions& opt) {
  Eigen::Matrix<double, M, 1> S = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Index row = opt.task.rows();
  S.head(row).noalias() = opt.task * c.S;
  for (int k = 0; k < opt.num_stacked; ++k) {
    const StackedEndpoint& e = opt.stacked[static_cast<std::size_t>(k)];
    S.segment(row, e.task.rows()).noalias() = e.task * c.S_stacked[static_cast<std::size_t>(k)];
    row += e.task.rows();
  }
  return S;
}

// the laws after the checks, from data.J_GJ and the base coupling in data
ControlStatus controller_step(const Model& model, Data& data, ControllerData& cd,
                              const Command& command, const ControllerOptions& opt,
                              Eigen::Ref<Eigen::VectorXd> qd);

// bad arguments, options or command, or a law undefined for the model and task: the status,
// else Ok
ControlCode check(const Model& model, const Data& data, const ControllerData& cd,
                  const Command& command, const ControllerOptions& opt, Eigen::Index qd_size) {
  const int n = model.num_q();
  if (data.model_id != model.id() || cd.model_id != model.id() || qd_size != n ||
      cd.n.size() != n || opt.endpoint < 0 || opt.endpoint >= model.num_endpoints())
    return ControlCode::BadArgument;
  if (!options_ok(opt)) return ControlCode::BadOptions;
  if (!stacked_in_model(model, opt)) return ControlCode::BadArgument;
  if (!command_ok(command, opt)) return ControlCode::BadCommand;
  const int m = task_rows(opt);
  const bool null_space_law =
      opt.law == ControlLaw::NullSpace || opt.law == ControlLaw::ScNullSpace;
  if (n < m || (null_space_law && n == m)) return ControlCode::NotRedundant;
  if (opt.law == ControlLaw::ScAdjugate && n != m) return ControlCode::NotSquare;
  return ControlCode::Ok;
}

// after the law: the joint-rate limits, one factor for the whole vector (the speed ratio
// scales with it)
void limit_rates(const ControllerData& cd, const ControllerOptions& opt, ControlStatus& st,
                 Eigen::Ref<Eigen::VectorXd> qd) {
  const bool model_limits = opt.model_rate_limits && cd.has_rate_limits;
  if (!model_limits && std::isinf(opt.max_joint_rate)) return;
  double scale = 1.0;
  for (Eigen::Index k = 0; k < qd.size(); ++k) {
    const double limit =
        model_limits ? std::min(cd.rate_limit(k), opt.max_joint_rate) : opt.max_joint_rate;
    if (std::abs(qd(k)) * scale > limit) {
      scale = limit / std::abs(qd(k));
      st.limited_joint = static_cast<int>(k);
    }
  }
  if (st.limited_joint >= 0) {
    qd *= scale;
    st.rate_scale = scale;
    st.speed_ratio *= scale;
    st.limit = ControlLimit::JointRate;
  }
}

// a coordinate at or past a position limit that the rates move further out: zero rates
void stop_at_position_limits(const ControllerData& cd, const ControllerOptions& opt,
                             const Eigen::VectorXd& q, ControlStatus& st,
                             Eigen::Ref<Eigen::VectorXd> qd) {
  if (!st.ok() || !opt.model_position_limits || !cd.has_position_limits) return;
  for (Eigen::Index k = 0; k < qd.size(); ++k) {
    if ((q(k) <= cd.lower(k) && qd(k) < 0.0) || (q(k) >= cd.upper(k) && qd(k) > 0.0)) {
      qd.setZero();
      st.limit = ControlLimit::JointPosition;
      st.limited_joint = static_cast<int>(k);
      st.rate_scale = 0.0;
      st.speed_ratio = 0.0;
      return;
    }
  }
}

}  // namespace

double speed_reference(const Model& model, Data& data, ControllerData& cd,
                       const ControllerOptions& opt) {
  const bool sc_law = opt.law == ControlLaw::ScPseudoinverse ||
                      opt.law == ControlLaw::ScNullSpace || opt.law == ControlLaw::ScAdjugate;
  if (!sc_law || data.model_id != model.id() || cd.model_id != model.id() || !options_ok(opt) ||
      !data.J_GJ.allFinite() || !stacked_in_model(model, opt))
    return 0.0;
  const int m = task_rows(opt);
  if (opt.law == ControlLaw::ScAdjugate && model.num_q() != m) return 0.0;
  if (m > 6) {
    const StackedJacobianSvd::Rows& J_t = task_jacobian<12>(model, data, cd, opt, cd.J_stacked);
    if (opt.law == ControlLaw::ScAdjugate)
      return TaskSquare<12>(J_t.topLeftCorner(m, m)).determinant();
    cd.svd_stacked.compute(J_t, m);
    return svd_determinant(cd.svd_stacked);
  }
  const Matrix6Xd& J_t = opt.num_stacked == 0 && is_all_six(opt.task)
                             ? data.J_GJ
                             : task_jacobian<6>(model, data, cd, opt, cd.J_t);
  if (opt.law == ControlLaw::ScAdjugate)
    return TaskSquare<6>(J_t.topLeftCorner(m, m)).determinant();
  cd.svd.compute(J_t, m);
  return svd_determinant(cd.svd);
}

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
  st = finite_rates(controller_step(model, data, cd, command, opt, qd), qd);
  stop_at_position_limits(cd, opt, state.q, st, qd);
  return st;
}

ControlStatus joint_rates_from_jacobian(const Model& model, Data& data, ControllerData& cd,
                                        const Eigen::VectorXd& q, const Command& command,
                                        const ControllerOptions& opt,
                                        Eigen::Ref<Eigen::VectorXd> qd) {
  ControlStatus st;
  if (qd.size() == model.num_q()) qd.setZero();
  st.code = check(model, data, cd, command, opt, qd.size());
  if (st.ok() && q.size() != model.num_q()) st.code = ControlCode::BadArgument;
  if (!st.ok()) return st;
  st = finite_rates(controller_step(model, data, cd, command, opt, qd), qd);
  stop_at_position_limits(cd, opt, q, st, qd);
  return st;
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

template <int M>
ControlStatus law_rates(const Model& model, Data& data, ControllerData& cd,
                        BasicJacobianSvd<M>& svd, Eigen::Matrix<double, M, M>& minor,
                        const Eigen::Matrix<double, M, Eigen::Dynamic>& J, int m,
                        const Eigen::Matrix<double, M, 1>& S, double l,
                        const ControllerOptions& opt, Eigen::Ref<Eigen::VectorXd> qd);
ControlStatus stacked_step(const Model& model, Data& data, ControllerData& cd,
                           const Command& command, const ControllerOptions& opt, int m,
                           Eigen::Ref<Eigen::VectorXd> qd);

ControlStatus controller_step(const Model& model, Data& data, ControllerData& cd,
                              const Command& command, const ControllerOptions& opt,
                              Eigen::Ref<Eigen::VectorXd> qd) {
  // a non-finite state (q, base pose) gives a non-finite J_GJ: refuse it before the
  // SVD, so that neither the rates nor the warm start see a NaN
  if (!data.J_GJ.allFinite()) {
    ControlStatus st;
    st.code = ControlCode::BadState;
    return st;
  }
  // a stacked task of more than 6 rows, or one end point's task (m <= 6): the paper's J_GJ and
  // S for the default task
  const int m = task_rows(opt);
  if (m > 6) return stacked_step(model, data, cd, command, opt, m, qd);
  const bool paper = opt.num_stacked == 0 && is_all_six(opt.task);
  const Matrix6Xd& J = paper ? data.J_GJ : task_jacobian<6>(model, data, cd, opt, cd.J_t);
  ControlStatus st =
      law_rates<6>(model, data, cd, cd.svd, cd.minor, J, m,
                   paper ? command.S : task_vector<6>(command, opt), command.l, opt, qd);
  if (st.ok()) limit_rates(cd, opt, st, qd);
  return st;
}

ControlStatus stacked_step(const Model& model, Data& data, ControllerData& cd,
                           const Command& command, const ControllerOptions& opt, int m,
                           Eigen::Ref<Eigen::VectorXd> qd) {
  StackedJacobianSvd::Square minor;
  const StackedJacobianSvd::Rows& J = task_jacobian<12>(model, data, cd, opt, cd.J_stacked);
  ControlStatus st = law_rates<12>(model, data, cd, cd.svd_stacked, minor, J, m,
                                   task_vector<12>(command, opt), command.l, opt, qd);
  if (st.ok()) limit_rates(cd, opt, st, qd);
  return st;
}

template <int M>
ControlStatus law_rates(const Model& model, Data& data, ControllerData& cd,
                        BasicJacobianSvd<M>& svd, Eigen::Matrix<double, M, M>& minor,
                        const Eigen::Matrix<double, M, Eigen::Dynamic>& J, int m,
                        const Eigen::Matrix<double, M, 1>& S, double l,
                        const ControllerOptions& opt, Eigen::Ref<Eigen::VectorXd> qd) {
  using Vec = Eigen::Matrix<double, M, 1>;
  ControlStatus st;
  const int n = static_cast<int>(qd.size());
  // the SVD of J_t; det = prod sigma^2 formed from sigma^2 / sigma_max^2
  svd.compute(J, m);
  const Vec& lambda = svd.sigma2;
  const double lmax = lambda.maxCoeff(),
               lmin = m == M ? lambda.minCoeff() : lambda.head(m).minCoeff();
  st.sigma_min = std::sqrt(lmin);
  st.det_JJt = svd_determinant(svd);
  const bool singular = !(lmin > 1e-28 * lmax);
  const Vec xd = l * S;
  // the speed ratio S' J qd / (l S' S): 0 without motion, else as each law gives it
  const double SS = S.squaredNorm();
  const bool moving = l > 0.0 && SS > 0.0;
  const double sc_ratio = opt.d_ref != 0.0 ? st.det_JJt / opt.d_ref : st.det_JJt;

  // Eq. (6) with gamma = 0, and damped least squares with variable damping
  if (opt.law == ControlLaw::Pseudoinverse || opt.law == ControlLaw::DampedLeastSquares) {
    if (opt.law == ControlLaw::Pseudoinverse && singular) {
      st.code = ControlCode::SingularJacobian;
      return st;
    }
    const double ratio = st.sigma_min / opt.dls_sigma_threshold;
    if (opt.law == ControlLaw::DampedLeastSquares && ratio < 1.0)
      st.lambda2 = (1.0 - ratio * ratio) * opt.dls_lambda_max * opt.dls_lambda_max;
    Vec w;
    for (int i = 0; i < M; ++i) {
      const double den = lambda(i) + st.lambda2;
      w(i) = den > 0.0 ? 1.0 / den : 0.0;
    }
    // qd = G diag(w) g, g = U' xd: S' J qd = sum lambda_i w_i g_i^2 / l
    const Vec g = svd.U.transpose() * xd;
    qd.noalias() = svd.G * g.cwiseProduct(w);
    if (moving) st.speed_ratio = lambda.cwiseProduct(w).dot(g.cwiseAbs2()) / (l * l * SS);
    return st;
  }

  // Eq. (14): l J' adj(J J') S
  if (opt.law == ControlLaw::ScPseudoinverse) {
    adjugate_product_of(svd, S, opt.d_ref, qd);
    qd *= l;
    if (moving) st.speed_ratio = sc_ratio;
    return st;
  }

  // the non-redundant SC law: l adj(J) S, J adj(J) S = det(J) S
  if (opt.law == ControlLaw::ScAdjugate) {
    adjugate_solve(J, m, S, minor, qd);
    qd *= opt.d_ref != 0.0 ? l / opt.d_ref : l;
    if (moving) st.speed_ratio = S.dot(J * qd) / (l * SS);  // det(J) / d_ref
    return st;
  }

  if (!model.free_base()) data.Ht_wphi.setZero();
  const int r = n - m;  // degrees of redundancy
  if (r > 1) {
    // Eq. (9) and (13) with a null-space basis N: qd = y - N C' f(C C') Ht_wphi y, C = Ht_wphi N,
    // f the pseudoinverse (Eq. 9) or the bounded inverse of sigma_c (Eq. 13) on C C''s
    // eigenvalues (for r = 1 the paper's c' / c'c)
    null_space_basis(svd, r, cd.N);
    const auto N = cd.N.leftCols(r);
    auto C = cd.C.leftCols(r);
    C.noalias() = data.Ht_wphi * N;
    st.cTc = C.squaredNorm();
    const bool sc = opt.law == ControlLaw::ScNullSpace;
    if (!sc && singular) {
      st.code = ControlCode::SingularJacobian;
      return st;
    }
    if ((!sc || opt.sigma_rule == SigmaRule::Literal) && st.cTc == 0.0) {
      st.code = ControlCode::VanishingC;
      return st;
    }
    if (sc) {
      adjugate_product_of(svd, S, opt.d_ref, cd.y);
      cd.y *= l;
    } else {
      spectral_product(svd, resolved_inverse(svd), xd, cd.y);
    }
    const Eigen::Matrix3d CCt = C * C.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(CCt);
    const Eigen::Vector3d& mu = eig.eigenvalues();  // increasing
    const int rank = std::min(r, 3);                // C C' has at most min(r, 3) non-zero ones
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int k = 3 - rank; k < 3; ++k) {
      if (!(mu(k) > 1e-14 * mu(2))) continue;  // round-off of a rank-deficient C
      if (!sc) {
        f(k) = 1.0 / mu(k);
      } else if (opt.sigma_rule == SigmaRule::InverseClamped) {
        st.sigma_saturated = st.sigma_saturated || !(mu(k) > opt.epsilon);
        f(k) = 1.0 / std::max(mu(k), opt.epsilon);
      } else {
        st.sigma_saturated = st.sigma_saturated || !(1.0 / mu(k) > opt.epsilon);
        f(k) = std::max(1.0 / mu(k), opt.epsilon);
      }
    }
    const Eigen::Vector3d z =
        eig.eigenvectors() *
        (f.cwiseProduct(eig.eigenvectors().transpose() * (data.Ht_wphi * cd.y)));
    auto w = cd.w.head(r);
    w.noalias() = C.transpose() * z;
    qd = cd.y;
    qd.noalias() -= N * w;
    if (moving) st.speed_ratio = sc ? sc_ratio : 1.0;
    return st;
  }

  // null vector of J_t: cofactors, normalised for the unit rule; along a
  // trajectory, or at rank < m, the unit vector orthogonal to the m right
  // singular vectors G_i (sign continuity makes the two the same)
  if (opt.null_vector == NullVectorRule::Cofactor || !cd.has_previous_n)
    cofactor_null_vector(J, m, minor, cd.n);
  if (opt.null_vector == NullVectorRule::UnitContinuous) {
    const double norm = cd.n.norm();
    if (!cd.has_previous_n && norm > 1e-150 && !singular)
      cd.n /= norm;
    else
      orthogonal_complement(svd, cd.has_previous_n ? &cd.n_previous : nullptr, cd.n);
    if (cd.has_previous_n && cd.n.dot(cd.n_previous) < 0.0) cd.n = -cd.n;
    cd.n_previous = cd.n;
    cd.has_previous_n = true;
  }
  // c = Ht_wphi n (Eq. 2 terms from the base coupling of generalized_jacobian)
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
    spectral_product(svd, m == M ? Vec(lambda.cwiseInverse()) : resolved_inverse(svd), xd, cd.y);
    const double gamma = -cd.c.dot(data.Ht_wphi * cd.y) / st.cTc;
    qd = cd.y + gamma * cd.n;
    if (moving) st.speed_ratio = 1.0;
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
  adjugate_product_of(svd, S, opt.d_ref, cd.y);
  cd.y *= l;
  qd = cd.y - (sigma_c * cd.c.dot(data.Ht_wphi * cd.y)) * cd.n;
  if (moving) st.speed_ratio = sc_ratio;
  return st;
}

}  // namespace

}  // namespace spacedyn
