// The same operations on models/rrc7.urdf through spacedyn, MuJoCo 2.2 (free base: free joint
// + 7 hinges, nv = 13) and Orocos KDL 1.5 (fixed base: the chain satellite -> end_effector),
// in one run, then a table "operation  ours_ns  theirs_ns  ours/theirs" of CPU-time medians.
//   ./build/bench/bench_oracles --benchmark_min_time=0.1
// Each library reads the URDF itself (ours: import_urdf_file; MuJoCo: its URDF compiler; KDL:
// kdl_parser). Before timing, both sides are evaluated on the same states and the run aborts if
// any result differs by more than 1e-9 relative (max |a - b| / max |b|), so every ratio compares
// the same numbers. Every iteration takes the next of 1024 pre-generated states
// (bench_support.hpp), the same states on both sides. What each side computes per row:
// docs/benchmarks.md, "Against KDL and MuJoCo (same run)". Built without KDL or MuJoCo
// (SPACEDYN_HAVE_KDL / SPACEDYN_HAVE_MUJOCO undefined), their rows are left out.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "spacedyn/spacedyn.hpp"

#ifdef SPACEDYN_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif
#ifdef SPACEDYN_HAVE_KDL
#include <kdl/config.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif

#if !defined(SPACEDYN_HAVE_MUJOCO) && !defined(SPACEDYN_HAVE_KDL)
int main() {
  std::printf("bench_oracles: built without KDL and MuJoCo, nothing to compare\n");
  return 0;
}
#else
namespace {

using namespace spacedyn;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kUrdf = std::string(SPACEDYN_SOURCE_DIR) + "/models/rrc7.urdf";
constexpr double kTolerance = 1e-9;  // relative agreement required before timing
constexpr int kChecked = 16;         // states of the pool compared at setup

// ---- set-up agreement -----------------------------------------------------

struct Agreement {
  std::string quantity;
  double max_abs = 0.0, max_rel = 0.0, scale = 0.0;
};
std::vector<Agreement> agreements;

// Records max |a - b| and max |a - b| / max |b| over the checked states.
void agree(const std::string& quantity, const MatrixXd& ours, const MatrixXd& theirs) {
  auto it = std::find_if(agreements.begin(), agreements.end(),
                         [&](const Agreement& a) { return a.quantity == quantity; });
  if (it == agreements.end()) it = agreements.insert(agreements.end(), {quantity});
  if (ours.rows() != theirs.rows() || ours.cols() != theirs.cols()) {
    it->max_abs = it->max_rel = HUGE_VAL;
    return;
  }
  const double d = (ours - theirs).cwiseAbs().maxCoeff();
  const double s = std::max(theirs.cwiseAbs().maxCoeff(), 1e-300);
  it->max_abs = std::max(it->max_abs, d);
  it->max_rel = std::max(it->max_rel, d / s);
  it->scale = std::max(it->scale, s);
}

// ---- ours -------------------------------------------------------------------

struct Ours {
  UrdfImport import;
  Model model;
  Data data;
  std::vector<bench::Sample> pool;  // loads without end-point wrenches
  std::size_t i = 0;
  explicit Ours(const UrdfOptions& o)
      : import(import_urdf_file(kUrdf, o)),
        model(import.parameters),
        data(model),
        pool(bench::sample_pool(model)) {
    for (bench::Sample& s : pool) s.loads.wrench_E.setZero();
    if (!model.free_base())
      for (bench::Sample& s : pool) {  // KDL's chain starts at the base frame: W = B
        s.state.p_WB.setZero();
        s.state.q_WB.setIdentity();
        s.loads.F_B.setZero();
        s.loads.T_B.setZero();
      }
  }
  const bench::Sample& next() {
    i = (i + 1) % pool.size();
    return pool[i];
  }
};

// The timed operations of ours, by name.
std::map<std::string, std::function<void(benchmark::State&)> > our_operations(Ours& o) {
  std::map<std::string, std::function<void(benchmark::State&)> > ops;
  ops["forward_kinematics"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      forward_kinematics(o.model, o.data, o.next().state);
      benchmark::DoNotOptimize(o.data.p_WE[0].data());
      benchmark::ClobberMemory();
    }
  };
  ops["inertia_matrix"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      benchmark::DoNotOptimize(inertia_matrix(o.model, o.data, o.next().state).data());
      benchmark::ClobberMemory();
    }
  };
  ops["inverse_dynamics"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      const bench::Sample& s = o.next();
      benchmark::DoNotOptimize(inverse_dynamics(o.model, o.data, s.state, s.acc).data());
      benchmark::ClobberMemory();
    }
  };
  ops["forward_dynamics"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      const bench::Sample& s = o.next();
      benchmark::DoNotOptimize(forward_dynamics(o.model, o.data, s.state, s.loads).data());
      benchmark::ClobberMemory();
    }
  };
  ops["forward_dynamics_crba"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      const bench::Sample& s = o.next();
      benchmark::DoNotOptimize(forward_dynamics_crba(o.model, o.data, s.state, s.loads).data());
      benchmark::ClobberMemory();
    }
  };
  ops["endpoint_jacobian"] = [&o](benchmark::State& st) {
    for (auto _ : st) {
      benchmark::DoNotOptimize(endpoint_jacobian(o.model, o.data, o.next().state, 0).data());
      benchmark::ClobberMemory();
    }
  };
  return ops;
}

// The URDF link that is the base body's own frame.
const UrdfFrame& base_frame(const UrdfImport& im) {
  for (const UrdfFrame& f : im.frames)
    if (f.body == 0 && !f.merged) return f;
  throw std::runtime_error("no base link");
}

// ---- MuJoCo -----------------------------------------------------------------

#ifdef SPACEDYN_HAVE_MUJOCO
// The URDF frame of `name` (a link of the file) on its body.
const UrdfFrame& frame(const UrdfImport& im, const std::string& name) {
  for (const UrdfFrame& f : im.frames)
    if (f.name == name) return f;
  throw std::runtime_error("no URDF frame " + name);
}

// MuJoCo's free joint: qpos = (origin of the body frame in W, quaternion w x y z), qvel = (velocity
// of that origin in W, angular velocity in the body frame). rrc7's base frame is its centroid
// (checked), so with R = A0 the generalized coordinates map by the orthogonal
// T = [[I, 0, 0], [0, R', 0], [0, 0, P]] (P: joint i -> its MuJoCo dof):
// qvel = T u, qacc = T acc, qfrc = T (F0, T0, tau), M = T HH T', and ours = T' theirs.
struct Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int nq = 0, nv = 0, end_body = -1;
  mjtNum p_FE[3] = {0, 0, 0};                  // end point in end_body's frame [m] (from the URDF)
  std::vector<mjtNum> qpos, qvel, qacc, qfrc;  // the pool, flattened
  std::vector<mjtNum> point, jacp, jacr, dense_M;
  std::size_t i = 0;
  std::size_t next() {
    i = (i + 1) % bench::kPoolSize;
    return i;
  }
  ~Mujoco() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads the same URDF in MuJoCo: a massless "space" root with a floating joint to the base (fused
// into the world by fusestatic, so the base gets a top-level free joint), inertias as written.
// The end_effector link carries no mass and is fused into link7 as well.
void load_mujoco(Mujoco& mj, const Ours& ours) {
  const UrdfImport& im = ours.import;
  std::string xml = read_text(kUrdf);
  const std::size_t robot = xml.find("<robot");
  const std::size_t at = xml.find('>', robot);
  if (robot == std::string::npos || at == std::string::npos)
    throw std::runtime_error(kUrdf + ": no <robot> element");
  const std::string base = base_frame(im).name;
  xml.insert(at + 1,
             "<mujoco><compiler fusestatic=\"true\" discardvisual=\"true\" "
             "balanceinertia=\"false\" inertiafromgeom=\"false\" angle=\"radian\"/></mujoco>"
             "<link name=\"spacedyn_space\"/><joint name=\"spacedyn_float\" type=\"floating\">"
             "<parent link=\"spacedyn_space\"/><child link=\"" +
                 base + "\"/></joint>");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("spacedyn_bench_oracles_" + std::to_string(::getpid()) + ".urdf"))
                               .string();
  std::ofstream(path) << xml;
  char error[1000] = "";
  mj.m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(path);
  if (!mj.m) throw std::runtime_error(std::string("MuJoCo: ") + error);
  mjModel* m = mj.m;
  // nothing we do not compute either: no contacts, constraints, passive forces or actuators
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                         mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION | mjDSBL_CLAMPCTRL |
                         mjDSBL_WARMSTART | mjDSBL_FILTERPARENT | mjDSBL_SENSOR;
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = ours.model.gravity()(k);
  mj.d = mj_makeData(m);
  mj.nq = m->nq;
  mj.nv = m->nv;
  const int n = ours.model.num_q();
  const int fj = mj_name2id(m, mjOBJ_JOINT, "spacedyn_float");
  const int bb = mj_name2id(m, mjOBJ_BODY, base.c_str());
  if (fj < 0 || bb < 0 || m->jnt_type[fj] != mjJNT_FREE || m->nv != 6 + n || m->nq != 7 + n)
    throw std::runtime_error("MuJoCo: expected a free joint on " + base + " and " +
                             std::to_string(n) + " hinges");
  const UrdfFrame& fb = frame(im, base);
  if (fb.p_LF.norm() > 1e-12 || !fb.R_LF.isIdentity(1e-12) ||
      Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * bb).norm() > 1e-12)
    throw std::runtime_error("the base frame is not at the base centroid: T above does not apply");
  // end point: a point of the MuJoCo body of its link (that link's URDF frame)
  const EndPoint& e = ours.model.endpoints()[0];
  const std::string& link = im.joints[static_cast<std::size_t>(e.link - 1)].child;
  mj.end_body = mj_name2id(m, mjOBJ_BODY, link.c_str());
  if (mj.end_body < 0) throw std::runtime_error("MuJoCo: no body " + link);
  const UrdfFrame &fl = frame(im, link), &fe = frame(im, im.end_points[0]);
  Eigen::Map<Eigen::Vector3d>(mj.p_FE) = fl.R_LF.transpose() * (fe.p_LF - fl.p_LF);

  // the pool in MuJoCo's coordinates
  const int qa = m->jnt_qposadr[fj], va = m->jnt_dofadr[fj];
  std::vector<int> qadr(static_cast<std::size_t>(n)), vadr(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, im.joints[static_cast<std::size_t>(j)].name.c_str());
    if (id < 0 || m->jnt_type[id] != mjJNT_HINGE)
      throw std::runtime_error("MuJoCo: no hinge " + im.joints[static_cast<std::size_t>(j)].name);
    qadr[static_cast<std::size_t>(j)] = m->jnt_qposadr[id];
    vadr[static_cast<std::size_t>(j)] = m->jnt_dofadr[id];
  }
  const auto N = bench::kPoolSize;
  mj.qpos.resize(N * static_cast<std::size_t>(mj.nq));
  for (auto* v : {&mj.qvel, &mj.qacc, &mj.qfrc}) v->resize(N * static_cast<std::size_t>(mj.nv));
  for (std::size_t s = 0; s < N; ++s) {
    const bench::Sample& x = ours.pool[s];
    const Eigen::Matrix3d Rt = x.state.q_WB.toRotationMatrix().transpose();
    mjtNum* qpos = &mj.qpos[s * static_cast<std::size_t>(mj.nq)];
    mjtNum* qvel = &mj.qvel[s * static_cast<std::size_t>(mj.nv)];
    mjtNum* qacc = &mj.qacc[s * static_cast<std::size_t>(mj.nv)];
    mjtNum* qfrc = &mj.qfrc[s * static_cast<std::size_t>(mj.nv)];
    Eigen::Map<Eigen::Vector3d>(qpos + qa) = x.state.p_WB;
    qpos[qa + 3] = x.state.q_WB.w();
    qpos[qa + 4] = x.state.q_WB.x();
    qpos[qa + 5] = x.state.q_WB.y();
    qpos[qa + 6] = x.state.q_WB.z();
    Eigen::Map<Eigen::Vector3d>(qvel + va) = x.state.v_WB;
    Eigen::Map<Eigen::Vector3d>(qvel + va + 3) = Rt * x.state.w_WB;
    Eigen::Map<Eigen::Vector3d>(qacc + va) = x.acc.head<3>();
    Eigen::Map<Eigen::Vector3d>(qacc + va + 3) = Rt * x.acc.segment<3>(3);
    Eigen::Map<Eigen::Vector3d>(qfrc + va) = x.loads.F_B;
    Eigen::Map<Eigen::Vector3d>(qfrc + va + 3) = Rt * x.loads.T_B;
    for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
      qpos[qadr[j]] = x.state.q(static_cast<Eigen::Index>(j));
      qvel[vadr[j]] = x.state.qd(static_cast<Eigen::Index>(j));
      qacc[vadr[j]] = x.acc(6 + static_cast<Eigen::Index>(j));
      qfrc[vadr[j]] = x.loads.tau(static_cast<Eigen::Index>(j));
    }
  }
  mj.point.assign(3, 0.0);
  mj.jacp.assign(3 * static_cast<std::size_t>(mj.nv), 0.0);
  mj.jacr.assign(3 * static_cast<std::size_t>(mj.nv), 0.0);
  mj.dense_M.assign(static_cast<std::size_t>(mj.nv * mj.nv), 0.0);
}

// The steps of each MuJoCo operation, inputs copied from the pool first (part of the time).
void mj_set(Mujoco& mj, std::size_t s, bool vel, bool acc, bool frc) {
  mjData* d = mj.d;
  const auto nq = static_cast<std::size_t>(mj.nq), nv = static_cast<std::size_t>(mj.nv);
  mju_copy(d->qpos, &mj.qpos[s * nq], mj.nq);
  if (vel) mju_copy(d->qvel, &mj.qvel[s * nv], mj.nv);
  if (acc) mju_copy(d->qacc, &mj.qacc[s * nv], mj.nv);
  if (frc) mju_copy(d->qfrc_applied, &mj.qfrc[s * nv], mj.nv);
}
void mj_do_kinematics(Mujoco& mj, std::size_t s) {
  mj_set(mj, s, false, false, false);
  mj_kinematics(mj.m, mj.d);
}
void mj_do_crb(Mujoco& mj, std::size_t s) {
  mj_set(mj, s, false, false, false);
  mj_kinematics(mj.m, mj.d);
  mj_comPos(mj.m, mj.d);
  mj_crb(mj.m, mj.d);
}
void mj_do_crb_dense(Mujoco& mj, std::size_t s) {
  mj_do_crb(mj, s);
  mj_fullM(mj.m, mj.dense_M.data(), mj.d->qM);
}
void mj_do_rne(Mujoco& mj, std::size_t s) {
  mj_set(mj, s, true, true, false);
  mj_kinematics(mj.m, mj.d);
  mj_comPos(mj.m, mj.d);
  mj_comVel(mj.m, mj.d);
  mj_rne(mj.m, mj.d, 1, mj.d->qfrc_inverse);
}
// qacc = M^-1 (qfrc_applied - bias) with only the pieces it needs
void mj_do_fd_minimal(Mujoco& mj, std::size_t s) {
  const mjModel* m = mj.m;
  mjData* d = mj.d;
  mj_set(mj, s, true, false, true);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  mju_sub(d->qfrc_smooth, d->qfrc_applied, d->qfrc_bias, m->nv);
  mj_solveM(m, d, d->qacc, d->qfrc_smooth, 1);
}
// mj_forward's stages (without sensors and energy; everything optional disabled)
void mj_do_fd_forward(Mujoco& mj, std::size_t s) {
  mj_set(mj, s, true, false, true);
  mj_fwdPosition(mj.m, mj.d);
  mj_fwdVelocity(mj.m, mj.d);
  mj_fwdActuation(mj.m, mj.d);
  mj_fwdAcceleration(mj.m, mj.d);
  mj_fwdConstraint(mj.m, mj.d);
}
void mj_do_jacobian(Mujoco& mj, std::size_t s) {
  mj_set(mj, s, false, false, false);
  mj_kinematics(mj.m, mj.d);
  mj_comPos(mj.m, mj.d);  // mj_jac needs cdof and subtree_com
  const int b = mj.end_body;
  mju_rotVecMat(mj.point.data(), mj.p_FE, mj.d->xmat + 9 * b);
  mju_addTo3(mj.point.data(), mj.d->xpos + 3 * b);
  mj_jac(mj.m, mj.d, mj.jacp.data(), mj.jacr.data(), mj.point.data(), b);
}

// Compares both sides on the first kChecked states of the pool.
void check_mujoco(Mujoco& mj, Ours& o) {
  const mjModel* m = mj.m;
  const mjData* d = mj.d;
  const int n = o.model.num_q(), nv = mj.nv;
  const int fj = mj_name2id(m, mjOBJ_JOINT, "spacedyn_float");
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  for (int s = 0; s < kChecked; ++s) {
    const bench::Sample& x = o.pool[static_cast<std::size_t>(s)];
    const Eigen::Matrix3d R = x.state.q_WB.toRotationMatrix();
    MatrixXd T = MatrixXd::Zero(nv, nv);
    const int va = m->jnt_dofadr[fj];
    T.block<3, 3>(va, 0).setIdentity();
    T.block<3, 3>(va + 3, 3) = R.transpose();
    std::vector<int> dof(static_cast<std::size_t>(n)), body(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      const UrdfJoint& uj = o.import.joints[static_cast<std::size_t>(j)];
      const int id = mj_name2id(m, mjOBJ_JOINT, uj.name.c_str());
      dof[static_cast<std::size_t>(j)] = m->jnt_dofadr[id];
      body[static_cast<std::size_t>(j)] = mj_name2id(m, mjOBJ_BODY, uj.child.c_str());
      T(m->jnt_dofadr[id], 6 + j) = 1.0;
    }
    const auto vec = [&](const mjtNum* p) { return Eigen::Map<const VectorXd>(p, nv); };

    // kinematics: link frames (URDF link frames), centroids, end point
    mj_do_kinematics(mj, static_cast<std::size_t>(s));
    forward_kinematics(o.model, o.data, x.state);
    MatrixXd p_ours(3, 2 * n + 1), p_mj(3, 2 * n + 1), R_ours(3, 3 * n), R_mj(3, 3 * n);
    for (int j = 0; j < n; ++j) {
      const auto b = static_cast<std::size_t>(j + 1);
      const int mb = body[static_cast<std::size_t>(j)];
      const UrdfFrame& f = frame(o.import, o.import.joints[b - 1].child);
      p_ours.col(2 * j) = o.data.p_WL[b] + o.data.R_WL[b] * f.p_LF;
      p_mj.col(2 * j) = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * mb);
      p_ours.col(2 * j + 1) = o.data.p_WL[b];
      p_mj.col(2 * j + 1) = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * mb);
      R_ours.block<3, 3>(0, 3 * j) = o.data.R_WL[b] * f.R_LF;
      R_mj.block<3, 3>(0, 3 * j) = Eigen::Map<const RowMajor3>(d->xmat + 9 * mb);
    }
    mj_do_jacobian(mj, static_cast<std::size_t>(s));  // computes the end point
    p_ours.col(2 * n) = o.data.p_WE[0];
    p_mj.col(2 * n) = Eigen::Map<const Eigen::Vector3d>(mj.point.data());
    agree("MuJoCo: link frame origins, centroids, end point [m]", p_ours, p_mj);
    agree("MuJoCo: link frame rotations", R_ours, R_mj);

    // end-point Jacobian, joint columns
    const Matrix6Xd& J_m = endpoint_jacobian(o.model, o.data, x.state, 0);
    Matrix6Xd J_mj(6, n);
    for (int j = 0; j < n; ++j)
      for (int r = 0; r < 3; ++r) {
        J_mj(r, j) = mj.jacp[static_cast<std::size_t>(r * nv + dof[static_cast<std::size_t>(j)])];
        J_mj(3 + r, j) =
            mj.jacr[static_cast<std::size_t>(r * nv + dof[static_cast<std::size_t>(j)])];
      }
    agree("MuJoCo: end-point Jacobian J_m", J_m, J_mj);

    // mass matrix
    mj_do_crb_dense(mj, static_cast<std::size_t>(s));
    const MatrixXd M = Eigen::Map<const MatrixXd>(mj.dense_M.data(), nv, nv);
    agree("MuJoCo: mass matrix HH = T' M T", inertia_matrix(o.model, o.data, x.state),
          T.transpose() * M * T);

    // inverse dynamics
    mj_do_rne(mj, static_cast<std::size_t>(s));
    agree("MuJoCo: inverse dynamics (F0, T0, tau)",
          inverse_dynamics(o.model, o.data, x.state, x.acc), T.transpose() * vec(d->qfrc_inverse));

    // forward dynamics, both MuJoCo pipelines against both of ours
    mj_do_fd_minimal(mj, static_cast<std::size_t>(s));
    const VectorXd acc_minimal = T.transpose() * vec(d->qacc);
    mj_do_fd_forward(mj, static_cast<std::size_t>(s));
    const VectorXd acc_forward = T.transpose() * vec(d->qacc);
    const VectorXd aba = forward_dynamics(o.model, o.data, x.state, x.loads);
    agree("MuJoCo: forward dynamics acc (ABA vs minimal)", aba, acc_minimal);
    agree("MuJoCo: forward dynamics acc (ABA vs mj_fwd*)", aba, acc_forward);
    agree("MuJoCo: forward dynamics acc (CRBA vs minimal)",
          forward_dynamics_crba(o.model, o.data, x.state, x.loads), acc_minimal);
  }
}
#endif

// ---- KDL --------------------------------------------------------------------

#ifdef SPACEDYN_HAVE_KDL
struct Kdl {
  KDL::Chain chain;
  std::vector<KDL::JntArray> q, qd, qdd, tau;  // the pool
  KDL::Wrenches no_wrench;
  std::size_t i = 0;
  std::size_t next() {
    i = (i + 1) % bench::kPoolSize;
    return i;
  }
};

void load_kdl(Kdl& k, const Ours& o) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(kUrdf, tree)) throw std::runtime_error("kdl_parser: " + kUrdf);
  const std::string& base = base_frame(o.import).name;
  if (!tree.getChain(base, o.import.end_points[0], k.chain))
    throw std::runtime_error("KDL: no chain " + base + " -> " + o.import.end_points[0]);
  const int n = o.model.num_q();
  if (static_cast<int>(k.chain.getNrOfJoints()) != n)
    throw std::runtime_error("KDL: chain has a different number of joints");
  int j = 0;  // KDL joint order must be ours
  for (const KDL::Segment& seg : k.chain.segments)
    if (seg.getJoint().getType() != KDL::Joint::None &&
        seg.getJoint().getName() != o.import.joints[static_cast<std::size_t>(j++)].name)
      throw std::runtime_error("KDL: joint order differs at " + seg.getJoint().getName());
  k.no_wrench.assign(k.chain.getNrOfSegments(), KDL::Wrench::Zero());
  for (const bench::Sample& s : o.pool) {
    KDL::JntArray q(n), qd(n), qdd(n), tau(n);
    q.data = s.state.q;
    qd.data = s.state.qd;
    qdd.data = s.acc;
    tau.data = s.loads.tau;
    k.q.push_back(q);
    k.qd.push_back(qd);
    k.qdd.push_back(qdd);
    k.tau.push_back(tau);
  }
}

void check_kdl(Kdl& k, Ours& o, const KDL::Vector& g) {
  const int n = o.model.num_q();
  KDL::ChainFkSolverPos_recursive fk(k.chain);
  KDL::ChainJntToJacSolver jac(k.chain);
  KDL::ChainIdSolver_RNE rne(k.chain, g);
  KDL::ChainDynParam dyn(k.chain, g);
  KDL::ChainFdSolver_RNE fd(k.chain, g);
  KDL::Frame F;
  KDL::Jacobian J(static_cast<unsigned>(n));
  KDL::JntArray out(static_cast<unsigned>(n));
  KDL::JntSpaceInertiaMatrix M(static_cast<unsigned>(n));
  for (std::size_t s = 0; s < static_cast<std::size_t>(kChecked); ++s) {
    const bench::Sample& x = o.pool[s];
    if (fk.JntToCart(k.q[s], F) < 0 || jac.JntToJac(k.q[s], J) < 0)
      throw std::runtime_error("KDL: kinematics failed");
    forward_kinematics(o.model, o.data, x.state);
    Eigen::Matrix3d R_kdl;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_kdl(r, c) = F.M(r, c);
    agree("KDL: end point position [m]", o.data.p_WE[0],
          Eigen::Vector3d(F.p.x(), F.p.y(), F.p.z()));
    agree("KDL: end point rotation", o.data.R_WE[0], R_kdl);
    agree("KDL: end-point Jacobian J_m", endpoint_jacobian(o.model, o.data, x.state, 0), J.data);
    if (rne.CartToJnt(k.q[s], k.qd[s], k.qdd[s], k.no_wrench, out) < 0)
      throw std::runtime_error("KDL: RNE failed");
    agree("KDL: inverse dynamics tau", inverse_dynamics(o.model, o.data, x.state, x.acc), out.data);
    if (dyn.JntToMass(k.q[s], M) < 0) throw std::runtime_error("KDL: JntToMass failed");
    agree("KDL: mass matrix", inertia_matrix(o.model, o.data, x.state), M.data);
    if (fd.CartToJnt(k.q[s], k.qd[s], k.tau[s], k.no_wrench, out) < 0)
      throw std::runtime_error("KDL: forward dynamics failed");
    agree("KDL: forward dynamics qdd (ABA)", forward_dynamics(o.model, o.data, x.state, x.loads),
          out.data);
    agree("KDL: forward dynamics qdd (CRBA)",
          forward_dynamics_crba(o.model, o.data, x.state, x.loads), out.data);
  }
}
#endif

// ---- the ratio table ---------------------------------------------------------

// Forwards to the console and keeps each benchmark's CPU time per iteration [ns].
class Collector : public benchmark::ConsoleReporter {
 public:
  Collector() : ConsoleReporter(::isatty(STDOUT_FILENO) ? OO_Defaults : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string& name = r.run_name.function_name;
      if (r.run_type == Run::RT_Iteration)
        iterations_[name].push_back(r.GetAdjustedCPUTime());
      else if (r.aggregate_name == "median")
        medians_[name] = r.GetAdjustedCPUTime();
    }
  }
  /// The median over repetitions, NaN if the benchmark did not run.
  double median(const std::string& name) const {
    if (auto it = medians_.find(name); it != medians_.end()) return it->second;
    auto it = iterations_.find(name);
    if (it == iterations_.end() || it->second.empty()) return std::nan("");
    std::vector<double> t = it->second;
    std::sort(t.begin(), t.end());
    const std::size_t h = t.size() / 2;
    return t.size() % 2 ? t[h] : 0.5 * (t[h - 1] + t[h]);
  }

 private:
  std::map<std::string, std::vector<double> > iterations_;
  std::map<std::string, double> medians_;
};

// The 1-minute load average (/proc/loadavg), or "?".
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  return in >> one ? one : "?";
}

struct Row {
  std::string label, ours, theirs;  // table label, benchmark names
};

}  // namespace

int main(int argc, char** argv) {
  // three repetitions unless the command line says otherwise (later flags win)
  std::vector<char*> args{argv[0]};
  std::string reps = "--benchmark_repetitions=3";
  args.push_back(reps.data());
  for (int a = 1; a < argc; ++a) args.push_back(argv[a]);
  int nargs = static_cast<int>(args.size());
  benchmark::Initialize(&nargs, args.data());
  if (benchmark::ReportUnrecognizedArguments(nargs, args.data())) return 1;

  std::vector<Row> rows;
  const auto add = [](const std::string& name, std::function<void(benchmark::State&)> f) {
    benchmark::RegisterBenchmark(name.c_str(), [f](benchmark::State& st) {
      f(st);
    })->Unit(benchmark::kNanosecond);
  };
  try {
#ifdef SPACEDYN_HAVE_MUJOCO
    static Ours free_ours(UrdfOptions{});
    static Mujoco mj;
    load_mujoco(mj, free_ours);
    check_mujoco(mj, free_ours);
    auto ops = our_operations(free_ours);
    for (const auto& [name, f] : ops) add("ours_free/" + name, f);
    const std::vector<std::pair<std::string, void (*)(Mujoco&, std::size_t)> > mj_ops{
        {"mj_kinematics", mj_do_kinematics},
        {"mj_kinematics+comPos+crb", mj_do_crb},
        {"mj_kinematics+comPos+crb+fullM", mj_do_crb_dense},
        {"mj_kinematics+comPos+comVel+rne", mj_do_rne},
        {"mj_fd_minimal", mj_do_fd_minimal},
        {"mj_fwd_stages", mj_do_fd_forward},
        {"mj_kinematics+comPos+jac", mj_do_jacobian},
        {"input_copy", [](Mujoco& m, std::size_t s) { mj_set(m, s, true, true, true); }}};
    for (const auto& [name, step] : mj_ops)
      add("mujoco/" + name, [step = step](benchmark::State& st) {
        for (auto _ : st) {
          step(mj, mj.next());
          benchmark::DoNotOptimize(mj.d->qacc);
          benchmark::ClobberMemory();
        }
      });
    rows.insert(rows.end(), {{"MuJoCo  forward kinematics", "ours_free/forward_kinematics",
                              "mujoco/mj_kinematics"},
                             {"MuJoCo  mass matrix (sparse qM)", "ours_free/inertia_matrix",
                              "mujoco/mj_kinematics+comPos+crb"},
                             {"MuJoCo  mass matrix (dense, + mj_fullM)", "ours_free/inertia_matrix",
                              "mujoco/mj_kinematics+comPos+crb+fullM"},
                             {"MuJoCo  inverse dynamics (RNEA)", "ours_free/inverse_dynamics",
                              "mujoco/mj_kinematics+comPos+comVel+rne"},
                             {"MuJoCo  forward dynamics ABA vs CRB+LDL",
                              "ours_free/forward_dynamics", "mujoco/mj_fd_minimal"},
                             {"MuJoCo  forward dynamics CRBA vs CRB+LDL",
                              "ours_free/forward_dynamics_crba", "mujoco/mj_fd_minimal"},
                             {"MuJoCo  forward dynamics ABA vs mj_fwd*",
                              "ours_free/forward_dynamics", "mujoco/mj_fwd_stages"},
                             {"MuJoCo  end-point Jacobian", "ours_free/endpoint_jacobian",
                              "mujoco/mj_kinematics+comPos+jac"}});
    std::printf("MuJoCo %d.%d.%d: nq %d, nv %d\n", mj_version() / 100, mj_version() / 10 % 10,
                mj_version() % 10, mj.nq, mj.nv);
#endif
#ifdef SPACEDYN_HAVE_KDL
    UrdfOptions fixed;
    fixed.fixed_base = true;
    fixed.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // a fixed arm in the lab: gravity on
    static Ours fixed_ours(fixed);
    static Kdl kdl;
    const KDL::Vector g(fixed.gravity.x(), fixed.gravity.y(), fixed.gravity.z());
    load_kdl(kdl, fixed_ours);
    check_kdl(kdl, fixed_ours, g);
    for (const auto& [name, f] : our_operations(fixed_ours)) add("ours_fixed/" + name, f);
    static KDL::ChainFkSolverPos_recursive kdl_fk(kdl.chain);
    static KDL::ChainJntToJacSolver kdl_jac(kdl.chain);
    static KDL::ChainIdSolver_RNE kdl_rne(kdl.chain, g);
    static KDL::ChainDynParam kdl_dyn(kdl.chain, g);
    static KDL::ChainFdSolver_RNE kdl_fd(kdl.chain, g);
    static KDL::Frame F;
    static KDL::Jacobian J(kdl.chain.getNrOfJoints());
    static KDL::JntArray out(kdl.chain.getNrOfJoints());
    static KDL::JntSpaceInertiaMatrix M(kdl.chain.getNrOfJoints());
    const auto kdl_loop = [](auto&& step, auto* result) {
      return [step, result](benchmark::State& st) {
        for (auto _ : st) {
          step(kdl.next());
          benchmark::DoNotOptimize(result);
          benchmark::ClobberMemory();
        }
      };
    };
    add("kdl/ChainFkSolverPos_recursive",
        kdl_loop([](std::size_t s) { kdl_fk.JntToCart(kdl.q[s], F); }, &F));
    add("kdl/ChainJntToJacSolver",
        kdl_loop([](std::size_t s) { kdl_jac.JntToJac(kdl.q[s], J); }, &J));
    add("kdl/ChainIdSolver_RNE", kdl_loop(
                                     [](std::size_t s) {
                                       kdl_rne.CartToJnt(kdl.q[s], kdl.qd[s], kdl.qdd[s],
                                                         kdl.no_wrench, out);
                                     },
                                     &out));
    add("kdl/ChainDynParam::JntToMass",
        kdl_loop([](std::size_t s) { kdl_dyn.JntToMass(kdl.q[s], M); }, &M));
    add("kdl/ChainFdSolver_RNE", kdl_loop(
                                     [](std::size_t s) {
                                       kdl_fd.CartToJnt(kdl.q[s], kdl.qd[s], kdl.tau[s],
                                                        kdl.no_wrench, out);
                                     },
                                     &out));
    rows.insert(
        rows.end(),
        {{"KDL     forward kinematics (end frame)", "ours_fixed/forward_kinematics",
          "kdl/ChainFkSolverPos_recursive"},
         {"KDL     end-point Jacobian", "ours_fixed/endpoint_jacobian", "kdl/ChainJntToJacSolver"},
         {"KDL     inverse dynamics (RNEA)", "ours_fixed/inverse_dynamics",
          "kdl/ChainIdSolver_RNE"},
         {"KDL     mass matrix", "ours_fixed/inertia_matrix", "kdl/ChainDynParam::JntToMass"},
         {"KDL     forward dynamics ABA vs ChainFdSolver_RNE", "ours_fixed/forward_dynamics",
          "kdl/ChainFdSolver_RNE"},
         {"KDL     forward dynamics CRBA vs ChainFdSolver_RNE", "ours_fixed/forward_dynamics_crba",
          "kdl/ChainFdSolver_RNE"}});
    std::printf("Orocos KDL %s: %u joints, %u segments\n", KDL_VERSION_STRING,
                kdl.chain.getNrOfJoints(), kdl.chain.getNrOfSegments());
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_oracles: set-up failed: %s\n", e.what());
    return 1;
  }
  // agreement on the same states, before anything is timed
  bool ok = true;
  std::printf("\nAgreement on %d states (max |ours - theirs|, relative to max |theirs|):\n",
              kChecked);
  for (const Agreement& a : agreements) {
    std::printf("  %-56s %9.2e  %9.2e  (max |theirs| %.3g)\n", a.quantity.c_str(), a.max_abs,
                a.max_rel, a.scale);
    ok = ok && a.max_rel <= kTolerance;
  }
  if (!ok) {
    std::fprintf(stderr,
                 "bench_oracles: the libraries disagree beyond %.0e relative; the ratios "
                 "would not compare the same work. Aborting.\n",
                 kTolerance);
    return 1;
  }
  std::printf("\n");

  const std::string load_before = load_average();
  Collector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);
  benchmark::Shutdown();

  std::printf("\nCPU time per call, median over repetitions [ns] (same process, same states)\n");
  std::printf("%-52s %10s %10s %12s\n", "operation", "ours_ns", "theirs_ns", "ours/theirs");
  for (const Row& r : rows) {
    const double a = collector.median(r.ours), b = collector.median(r.theirs);
    if (std::isnan(a) || std::isnan(b)) continue;  // filtered out
    std::printf("%-52s %10.1f %10.1f %12.2f\n", r.label.c_str(), a, b, a / b);
  }
  if (const double c = collector.median("mujoco/input_copy"); !std::isnan(c))
    std::printf(
        "MuJoCo's times include copying qpos, qvel, qacc or qfrc_applied from the pool "
        "into mjData (all four: %.1f ns).\n",
        c);
  std::printf("1-minute load average: %s before the run, %s after.\n", load_before.c_str(),
              load_average().c_str());
  return 0;
}
#endif
