// The hot path allocates nothing: every kinematics, Jacobian, HH, RNE, forward
// dynamics, J_GJ, controller and teleop-tick call is run once (warm-up), then
// again between two marks while this executable counts every global operator
// new and every malloc/calloc/realloc/aligned allocation. The count must be 0.
// With -DSPACEDYN_EIGEN_NO_MALLOC_CHECK=ON (Debug) the library and this test
// are built with EIGEN_RUNTIME_NO_MALLOC and the measured call also runs under
// Eigen::internal::set_is_malloc_allowed(false), so Eigen asserts at the
// allocating expression itself.
#include <execinfo.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "rt_loop.hpp"
#include "spacedyn/centroid_jacobian.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

// Sanitizers own malloc: count through their allocator hooks instead of
// replacing malloc (operator new of the sanitizer runtime calls its allocator,
// so the hooks see it too).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SPACEDYN_SANITIZER_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define SPACEDYN_SANITIZER_MALLOC 1
#endif
#endif

namespace {

std::atomic<bool> g_armed{false};
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
// backtrace of the first allocation while armed
void* g_first_trace[48];
int g_first_trace_size = 0;

void note_allocation(std::atomic<long>& counter) {
  if (!g_armed.load(std::memory_order_relaxed)) return;
  if (counter.fetch_add(1, std::memory_order_relaxed) == 0 && g_news + g_mallocs == 1) {
    g_armed = false;  // backtrace() must not count itself
    g_first_trace_size = backtrace(g_first_trace, 48);
    g_armed = true;
  }
}

}  // namespace

#if defined(SPACEDYN_SANITIZER_MALLOC)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void malloc_hook(const volatile void*, std::size_t) { note_allocation(g_mallocs); }
void free_hook(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook);
}  // namespace
#else
// glibc's own entry points behind malloc & co.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  note_allocation(g_mallocs);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_allocation(g_mallocs);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation(g_mallocs);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation(g_mallocs);
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_allocation(g_mallocs);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation(g_mallocs);
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}  // extern "C"

// Every replaceable global operator new / delete.
namespace {
void* counted_new(std::size_t size, std::size_t alignment) {
  note_allocation(g_news);
  if (size == 0) size = 1;
  void* p = alignment > alignof(std::max_align_t) ? __libc_memalign(alignment, size)
                                                  : __libc_malloc(size);
  if (!p) throw std::bad_alloc();
  return p;
}
void* counted_new_nothrow(std::size_t size, std::size_t alignment) noexcept {
  try {
    return counted_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n, 0); }
void* operator new[](std::size_t n) { return counted_new(n, 0); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(n, 0);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(n, 0);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_new(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_new(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_nothrow(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  __libc_free(p);
}
#endif

namespace spacedyn {
namespace {

struct Allocations {
  long news = 0, mallocs = 0;
  std::string where;  // symbolised backtrace of the first one
};

// Runs f once to warm up, then once more counting allocations.
template <class F>
Allocations allocations_of(F&& f) {
  f();
  g_news = 0;
  g_mallocs = 0;
  g_first_trace_size = 0;
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  g_armed = true;
  f();
  g_armed = false;
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  Allocations a{g_news.load(), g_mallocs.load(), {}};
  if (g_first_trace_size > 0) {
    char** names = backtrace_symbols(g_first_trace, g_first_trace_size);
    for (int i = 0; names && i < g_first_trace_size; ++i) a.where += std::string("\n  ") + names[i];
    std::free(names);
  }
  return a;
}

::testing::AssertionResult allocates_nothing(const char* what, const Allocations& a) {
  if (a.news == 0 && a.mallocs == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": " << a.news << " operator new, " << a.mallocs
                                       << " malloc; first at:" << a.where;
}

#define EXPECT_NO_ALLOCATION(call) \
  EXPECT_TRUE(allocates_nothing(#call, allocations_of([&] { call; })))

TEST(NoAllocation, CountersSeeAllocations) {
  // the counters are live: a heap vector and an Eigen temporary are seen
  const Allocations a = allocations_of([] {
    std::vector<double>* v = new std::vector<double>(100);
    delete v;
  });
  EXPECT_GE(a.news + a.mallocs, 1);  // sanitizer builds see operator new as malloc
#if !defined(EIGEN_RUNTIME_NO_MALLOC)
  const Allocations b = allocations_of([] {
    Eigen::VectorXd x = Eigen::VectorXd::Ones(50);
    EXPECT_EQ(x.sum(), 50.0);
  });
  EXPECT_GE(b.mallocs, 1);
#endif
}

#if defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(NDEBUG)
TEST(NoAllocation, EigenMallocCheckIsLive) {
  // the build option really arms Eigen's check: a forbidden allocation asserts
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd x = Eigen::VectorXd::Ones(50);
        std::printf("%g\n", x.sum());
      },
      "heap allocation is forbidden");
}
#endif

// Every dynamics algorithm on one model.
void check_algorithms(const Model& model, unsigned seed) {
  Data data(model);
  const State s = test::random_state(model, seed);
  const Loads loads = test::random_loads(model, seed + 1);
  const Eigen::VectorXd acc = test::random_vector(model.num_v(), seed + 2);
  Eigen::VectorXd u(model.num_v());
  Vector6d PL = test::random_vector(6, seed + 3);
  State x = s;
  const int b = model.num_links();

  EXPECT_NO_ALLOCATION(forward_kinematics(model, data, s));
  EXPECT_NO_ALLOCATION(forward_velocities(model, data, s));
  EXPECT_NO_ALLOCATION(forward_accelerations(model, data, s, acc));
  EXPECT_NO_ALLOCATION(s.generalized_velocity(model, u));
  for (int k = 0; k < model.num_endpoints(); ++k) {
    EXPECT_NO_ALLOCATION(endpoint_jacobian(model, data, s, k));
    EXPECT_NO_ALLOCATION(generalized_jacobian(model, data, s, k));
    EXPECT_NO_ALLOCATION(generalized_jacobian_drift(model, data, s, k, PL));
  }
  for (int l = 1; l <= b; ++l) EXPECT_NO_ALLOCATION(link_jacobian(model, data, s, l));
  for (int f = 0; f < model.num_frames(); ++f) {
    EXPECT_NO_ALLOCATION(frame_pose(model, data, s, f));
    EXPECT_NO_ALLOCATION(frame_jacobian(model, data, s, f));
    EXPECT_NO_ALLOCATION(frame_twist(model, data, s, f));
    EXPECT_NO_ALLOCATION(frame_acceleration(model, data, s, acc, f));
    EXPECT_NO_ALLOCATION(frame_generalized_jacobian(model, data, s, f));
  }
  EXPECT_NO_ALLOCATION(base_jacobian(s.p_WB, data.p_WL[static_cast<std::size_t>(b)]));
  EXPECT_NO_ALLOCATION(inertia_matrix(model, data, s));
  EXPECT_NO_ALLOCATION(inverse_dynamics(model, data, s, acc));
  EXPECT_NO_ALLOCATION(inverse_dynamics(model, data, s, acc, loads.wrench_E));
  EXPECT_NO_ALLOCATION(forward_dynamics(model, data, s, loads));
  EXPECT_NO_ALLOCATION(forward_dynamics_crba(model, data, s, loads));
  EXPECT_NO_ALLOCATION(momentum(model, data, s));
  EXPECT_NO_ALLOCATION(reaction_inertia(model, data, s));
  EXPECT_NO_ALLOCATION(rk4_step(model, data, x, loads, 1e-3));
  // link wrenches (Loads::wrench_L) on every body: the same calls through their path
  Loads linked = loads;
  linked.wrench_L = Matrix6Xd::Constant(6, model.num_links() + 1, 0.5);
  EXPECT_NO_ALLOCATION(inverse_dynamics(model, data, s, acc, loads.wrench_E, linked.wrench_L));
  EXPECT_NO_ALLOCATION(inverse_dynamics(model, data, s, acc, Matrix6Xd(6, 0), linked.wrench_L));
  EXPECT_NO_ALLOCATION(forward_dynamics(model, data, s, linked));
  EXPECT_NO_ALLOCATION(forward_dynamics_crba(model, data, s, linked));
  EXPECT_NO_ALLOCATION(rk4_step(model, data, x, linked, 1e-3));
  EXPECT_NO_ALLOCATION(wrench_at_centroid(data.p_WL[1], data.p_WJ[1], linked.F_B, linked.T_B));
  EXPECT_NO_ALLOCATION(centroid_jacobian(model, data, s));
  EXPECT_NO_ALLOCATION(gravity_compensation(model, data, s));
  const Vector6d PL_model = model.free_base() ? PL : Vector6d::Zero();
  EXPECT_NO_ALLOCATION(base_twist_from_momentum(model, data, s, s.qd, PL_model));
  EXPECT_NO_ALLOCATION(rk4_kinematic_step(model, data, x, s.qd, PL_model, 1e-3));
}

TEST(NoAllocation, AlgorithmsOnRrc7) { check_algorithms(Model(rrc7_parameters()), 11); }

TEST(NoAllocation, AlgorithmsOnRandomFreeTree) {
  check_algorithms(Model(test::random_parameters(12, {})), 12);
}

TEST(NoAllocation, AlgorithmsOnFixedBaseTree) {
  check_algorithms(Model(test::two_arm_parameters(13, BaseType::Fixed)), 13);
}

// more than detail::kTreeLdltMaxDenseJoints joints: forward_dynamics_crba's tree-sparse path
// (HH = L' D L), on a free random tree and a fixed chain
TEST(NoAllocation, AlgorithmsOnTreeSparseFactorisationPath) {
  test::RandomModelOptions o;
  o.num_links = 12;
  check_algorithms(Model(test::random_parameters(15, o)), 15);
  o.base = BaseType::Fixed;
  o.BB = test::chain_parents(12);
  check_algorithms(Model(test::random_parameters(16, o)), 16);
}

// named frames on the base and on links (frame_pose, frame_jacobian, frame_twist,
// frame_acceleration, frame_generalized_jacobian), free and fixed base
TEST(NoAllocation, AlgorithmsWithNamedFrames) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    LinkParameters p = test::two_arm_parameters(14, base);
    for (int body : {0, 3, 5})
      p.frames.push_back(FrameParameters{"frame" + std::to_string(body), body,
                                         Eigen::Vector3d(0.1, -0.2, 0.3),
                                         Eigen::Vector3d(0.3, 0.2, -0.1)});
    check_algorithms(Model(p), 14);
  }
}

// mimic joints (a chain, a prismatic joint following a revolute one, offsets) with named frames:
// every call runs on the body model in Data::body[0] and projects its results
TEST(NoAllocation, AlgorithmsWithMimicJoints) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    LinkParameters p = test::two_arm_parameters(15, base);
    p.mimic.assign(6, std::nullopt);
    p.mimic[2] = Mimic{1, -1.5, 0.2};
    p.mimic[5] = Mimic{3, 0.5, -0.1};
    p.mimic[4] = Mimic{4, 0.05, 0.01};
    p.frames.push_back(FrameParameters{"on3", 3, Eigen::Vector3d(0.1, -0.2, 0.3),
                                       Eigen::Vector3d(0.3, 0.2, -0.1)});
    const Model model(p);
    ASSERT_TRUE(model.has_mimic());
    check_algorithms(model, 15);
  }
}

using spacedyn::test::kAllLaws;

TEST(NoAllocation, EveryControllerRegularSingularAndBadCommand) {
  const Model model(rrc7_parameters());
  Data data(model);
  ControllerData cdata(model);
  Eigen::VectorXd qd(7);
  Vector6d S = Vector6d::Zero();
  S(0) = S(2) = -1.0 / std::sqrt(2.0);
  State regular(model), stretched(model);
  regular.q = rrc7_q_init1();  // stretched: q = 0, every joint aligned
  const Command bad{Vector6d::Constant(std::nan("")), 1.0};
  for (const State* s : {&regular, &stretched})
    for (ControlLaw law : kAllLaws)
      for (NullVectorRule nr : {NullVectorRule::UnitContinuous, NullVectorRule::Cofactor})
        for (SigmaRule sr : {SigmaRule::InverseClamped, SigmaRule::Literal})
          for (const Command& c : {Command{S, 3.0}, bad}) {
            ControllerOptions o;
            o.law = law;
            o.null_vector = nr;
            o.sigma_rule = sr;
            o.d_ref = s == &regular ? 0.0 : 2.0;
            SCOPED_TRACE(::testing::Message()
                         << "law " << static_cast<int>(law) << " null " << static_cast<int>(nr)
                         << " sigma " << static_cast<int>(sr)
                         << (s == &regular ? " regular" : " stretched")
                         << (c.l == 3.0 ? "" : " bad command"));
            EXPECT_NO_ALLOCATION(joint_rates(model, data, cdata, *s, c, o, qd));
          }
  // the building blocks on their own
  generalized_jacobian(model, data, regular, 0);
  const Matrix6Xd J = data.J_GJ;
  EXPECT_NO_ALLOCATION(cdata.svd.compute(J));
  EXPECT_NO_ALLOCATION(adjugate_product(cdata.svd, S, 0.0, qd));
}

// every task size 1..6 (selected and weighted rows), every law the task defines (n = 7: the
// null-space laws with 7 - m degrees of redundancy), with the rate limits acting
TEST(NoAllocation, EveryTaskSizeAndLaw) {
  const Model model(rrc7_parameters());
  Data data(model);
  ControllerData cdata(model);
  Eigen::VectorXd qd(7);
  Vector6d S = Vector6d::Zero();
  S(0) = S(2) = -1.0 / std::sqrt(2.0);
  State s(model);
  s.q = rrc7_q_init2();
  for (int m = 1; m <= 6; ++m)
    for (const bool weighted : {false, true})
      for (ControlLaw law : kAllLaws) {
        ControllerOptions o;
        o.law = law;
        o.task = TaskMatrix::Identity(6, 6).topRows(m);
        if (weighted) o.task += 0.25 * TaskMatrix::Ones(m, 6);
        o.max_joint_rate = 0.01;
        cdata.reset();
        SCOPED_TRACE(::testing::Message() << "m " << m << " law " << law_name(law));
        ControlStatus st;
        EXPECT_NO_ALLOCATION(st = joint_rates(model, data, cdata, s, Command{S, 3.0}, o, qd));
        EXPECT_TRUE(st.ok());
        EXPECT_NO_ALLOCATION(st = joint_rates(model, data, cdata, s, Command{S, 3.0}, o, qd));
      }
  // the non-redundant law on a 6-joint arm with a full and a 6-row weighted task
  test::RandomModelOptions arm;
  arm.BB = {0, 1, 2, 3, 4, 5};
  arm.J_type = "RRRRRR";
  arm.SE = {0, 0, 0, 0, 0, 1};
  const Model six(test::random_parameters(60, arm));
  Data data6(six);
  ControllerData cdata6(six);
  const State s6 = test::random_state(six, 61);
  Eigen::VectorXd qd6(6);
  ControllerOptions o;
  o.law = ControlLaw::ScAdjugate;
  EXPECT_NO_ALLOCATION(joint_rates(six, data6, cdata6, s6, Command{S, 1.0}, o, qd6));
  o.task = TaskMatrix::Identity(6, 6) + 0.1 * TaskMatrix::Ones(6, 6);
  EXPECT_NO_ALLOCATION(joint_rates(six, data6, cdata6, s6, Command{S, 1.0}, o, qd6));
}

// stacked tasks of two end points, every law: two arms of three joints (n = 6: the
// non-redundant law on the 3 + 3 position task; with a mimic joint, the slow path of the
// stacked Jacobians) with a teleop tick of each mode, and two full twists (m = 12: the 12 x 12
// SVD, Cramer's rule) on arms of six and seven joints (n = 12, 14)
TEST(NoAllocation, StackedTasks) {
  struct Case {
    int per_arm;
    bool mimic;
    int m0, m1;
  };
  for (const Case& k : {Case{3, false, 2, 3}, Case{3, false, 3, 3}, Case{3, true, 2, 3},
                        Case{6, false, 6, 6}, Case{7, false, 6, 6}}) {
    const Model model(test::two_arm_parameters(k.per_arm, 62, k.mimic));
    Data data(model);
    ControllerData cdata(model);
    const State s = test::random_state(model, 63);
    Eigen::VectorXd qd(model.num_q());
    Command c;
    c.S(1) = 1.0;
    c.l = 0.1;
    c.S_stacked[0](2) = 1.0;
    ControllerOptions o;
    o.task = TaskMatrix::Identity(6, 6).topRows(k.m0);
    o.num_stacked = 1;
    o.stacked[0] = {1, TaskMatrix::Identity(6, 6).topRows(k.m1)};
    o.max_joint_rate = 0.01;
    for (ControlLaw law : kAllLaws) {
      o.law = law;
      cdata.reset();
      SCOPED_TRACE(::testing::Message()
                   << "n " << model.num_q() << " m " << k.m0 + k.m1 << " law " << law_name(law));
      EXPECT_NO_ALLOCATION(joint_rates(model, data, cdata, s, c, o, qd));
      EXPECT_NO_ALLOCATION(joint_rates(model, data, cdata, s, c, o, qd));
      EXPECT_NO_ALLOCATION(speed_reference(model, data, cdata, o));
    }
    if (k.per_arm != 3) continue;
    for (TeleopMode mode : {TeleopMode::Kinematic, TeleopMode::Dynamic}) {
      TeleopOptions t;
      t.mode = mode;
      t.command = c;
      t.controller = o;
      t.controller.law = ControlLaw::ScPseudoinverse;
      TeleopSimulation sim(model, t, s);
      SCOPED_TRACE(::testing::Message()
                   << "mimic " << k.mimic << " mode " << static_cast<int>(mode));
      EXPECT_NO_ALLOCATION(sim.step());
      EXPECT_TRUE(sim.state().q.allFinite());
    }
  }
}

TEST(NoAllocation, OneTeleopTickEveryModeAndLaw) {
  const Model model(rrc7_parameters());
  State s(model);
  s.q = rrc7_q_init1();
  for (TeleopMode mode : {TeleopMode::Kinematic, TeleopMode::Dynamic})
    for (ControlLaw law : kAllLaws) {
      TeleopOptions o;
      o.controller.law = law;
      o.mode = mode;
      o.command.S(0) = o.command.S(2) = -1.0 / std::sqrt(2.0);
      o.command.l = 0.1;
      o.max_joint_step = mode == TeleopMode::Kinematic ? 1e-2 : 0.0;
      o.momentum(4) = 0.5;  // a nonzero angular momentum
      TeleopSimulation sim(model, o, s);
      SCOPED_TRACE(::testing::Message()
                   << "law " << static_cast<int>(law) << " mode " << static_cast<int>(mode));
      EXPECT_NO_ALLOCATION(sim.step());
      EXPECT_TRUE(sim.state().q.allFinite());
    }
}

TEST(NoAllocation, RtTickWithMessagesLawSwitchAndTelemetry) {
  const Model model(rrc7_parameters());
  for (ControlLaw law : kAllLaws) {
    rt::LoopOptions o;
    o.teleop.controller.law = law;
    o.teleop.t_max = 1e300;
    o.telemetry_capacity = 64;
    State s(model);
    s.q = rrc7_q_init2();
    rt::Loop loop(model, o, s);
    rt::Message cmd, other_law;
    ASSERT_TRUE(rt::parse_line("cmd -1 0 -1 0 0 0 0.1", cmd));
    ASSERT_TRUE(rt::parse_line("law sc_nsm", other_law));
    loop.inbox.push(cmd);
    loop.tick(0, 0);
    // ticks with messages, a law switch and telemetry rows (popped and dropped)
    SCOPED_TRACE(law_name(law));
    EXPECT_NO_ALLOCATION({
      for (int i = 0; i < 200; ++i) {
        if (i % 50 == 0) loop.inbox.push(cmd);
        if (i == 100) loop.inbox.push(other_law);
        EXPECT_EQ(loop.tick(1000, 2000), rt::LoopStop::None);
        if (i % 2 == 0 && loop.front_row()) loop.pop_row();
      }
    });
    EXPECT_GT(loop.dropped_rows(), 0u);  // the ring filled up: the drop path ran too
  }
}

TEST(NoAllocation, RtTickWithLiveRecordsAndServeInbox) {
  // `rt --serve`: the live record of every tick (kept and dropped) and the server's inbox
  const Model model(rrc7_parameters());
  rt::LoopOptions o;
  o.teleop.t_max = 1e300;
  o.telemetry_capacity = 64;
  o.live_capacity = 8;
  State s(model);
  s.q = rrc7_q_init2();
  rt::Loop loop(model, o, s);
  rt::Message cmd, hold;
  ASSERT_TRUE(rt::parse_line("cmd 1 0 0 0 0 0 0.01", cmd));
  ASSERT_TRUE(rt::parse_line("hold", hold));
  loop.tick(0, 0);
  EXPECT_NO_ALLOCATION({
    for (int i = 0; i < 200; ++i) {
      if (i % 50 == 0) loop.serve_inbox.push(i % 100 == 0 ? cmd : hold);
      EXPECT_EQ(loop.tick(1000, 2000), rt::LoopStop::None);
      if (loop.front_row()) loop.pop_row();
      if (i % 3 == 0 && loop.live()->front()) loop.live()->pop();
    }
  });
  EXPECT_GT(loop.dropped_live(), 0u);  // the live ring filled up: the drop path ran too
}

}  // namespace
}  // namespace spacedyn
