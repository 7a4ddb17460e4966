// Model (model.hpp): every validation rule of model.cpp throws ModelError
// naming the link (or field) and the rule; derived constants and end-point
// chains on a tree.
#include <Eigen/Eigenvalues>
#include <limits>

#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/model.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::contains_all;

using spacedyn::test::kInf;
using spacedyn::test::kNaN;

using spacedyn::test::model_error;

// a valid tree: BB = {0, 1, 2, 0, 4, 1}, J_type RPRRPR, end points on links 3, 5, 6
LinkParameters valid() { return test::two_arm_parameters(1); }

TEST(Model, ValidTreeIsAccepted) {
  EXPECT_NO_THROW(Model{valid()});
  EXPECT_NO_THROW(Model{rrc7_parameters()});
}

// ---------------------------------------------------------------------------
// sizes

TEST(ModelValidation, EveryFieldSizeMustMatchBB) {
  struct Case {
    const char* field;
    void (*shrink)(LinkParameters&);
  };
  const Case cases[] = {
      {"J_type", [](LinkParameters& p) { p.J_type.pop_back(); }},
      {"SE", [](LinkParameters& p) { p.SE.pop_back(); }},
      {"m", [](LinkParameters& p) { p.m.pop_back(); }},
      {"inertia", [](LinkParameters& p) { p.inertia.pop_back(); }},
      {"c0", [](LinkParameters& p) { p.c0.pop_back(); }},
      {"ce", [](LinkParameters& p) { p.ce.pop_back(); }},
      {"Qi", [](LinkParameters& p) { p.Qi.pop_back(); }},
      {"Qe", [](LinkParameters& p) { p.Qe.pop_back(); }},
      {"link_names",
       [](LinkParameters& p) {
         p.link_names = {"a", "b"};
       }},
  };
  for (const Case& c : cases) {
    LinkParameters p = valid();
    c.shrink(p);
    EXPECT_TRUE(contains_all(model_error(p), {"model", std::string(c.field) + " has", "BB has 6"}))
        << c.field;
  }
  // too many entries too
  LinkParameters p = valid();
  p.m.push_back(1.0);
  EXPECT_TRUE(contains_all(model_error(p), {"m has 7 entries", "BB has 6"}));
}

// ---------------------------------------------------------------------------
// topology and joint types

TEST(ModelValidation, ParentMustPrecedeLink) {
  for (int bad : {4, 6}) {  // link 4 as its own parent, and a later link
    LinkParameters p = valid();
    p.BB[3] = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"link 4", "parent BB = " + std::to_string(bad)}));
  }
}

// known issue: with cc(2,3) present, a bad BB[3] is reported as "cc(2,3): link 2
// is not the parent of link 3 ... remove it" instead of naming BB
TEST(ModelValidation, BadParentIsReportedBeforeCcEntries) {
  for (int bad : {3, 5}) {
    LinkParameters p = valid();
    p.BB[2] = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"link 3", "parent BB = " + std::to_string(bad)}));
  }
}

TEST(ModelValidation, ParentMustNotBeNegative) {
  LinkParameters p = valid();
  p.BB[3] = -1;
  EXPECT_TRUE(contains_all(model_error(p), {"link 4", "parent BB = -1"}));
}

TEST(ModelValidation, JointTypeMustBeRorP) {
  for (char bad : {'X', 'r', 'p', ' '}) {
    LinkParameters p = valid();
    p.J_type[2] = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"link 3", "joint type", "not R or P"}))
        << "'" << bad << "'";
  }
}

// ---------------------------------------------------------------------------
// masses

TEST(ModelValidation, LinkMassMustNotBeNegative) {
  LinkParameters p = valid();
  p.m[2] = -1.0;
  EXPECT_TRUE(contains_all(model_error(p), {"link 3", "mass is negative (m = -1)"}));
}

TEST(ModelValidation, LinkMassMustBeFinite) {
  for (double bad : {kNaN, kInf, -kInf}) {
    LinkParameters p = valid();
    p.m[2] = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"link 3", "mass", "NaN or infinite"})) << bad;
  }
}

TEST(ModelValidation, BaseMassMustNotBeNegative) {
  for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
    LinkParameters p = valid();
    p.base = base;
    p.m0 = -2.0;
    EXPECT_TRUE(contains_all(model_error(p), {"base", "m0 is negative"}));
  }
}

TEST(ModelValidation, BaseMassMustBeFinite) {
  for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
    for (double bad : {kNaN, kInf}) {
      LinkParameters p = valid();
      p.base = base;
      p.m0 = bad;
      EXPECT_TRUE(contains_all(model_error(p), {"base", "m0", "NaN or infinite"})) << bad;
    }
  }
}

// A massless leaf moves nothing: the mass matrix would be singular.
TEST(ModelValidation, AMasslessLeafIsRefused) {
  LinkParameters p = valid();
  p.m[2] = 0.0;
  p.inertia[2].setZero();
  EXPECT_TRUE(contains_all(model_error(p), {"link 3", "has no mass", "joint 3 moves nothing"}));
  p.m[2] = 1.0;
  p.m[1] = 0.0;  // link 2 carries link 3: a massless gimbal is fine
  p.inertia[1].setZero();
  EXPECT_EQ(model_error(p), "<no ModelError>");
}

// ---------------------------------------------------------------------------
// inertias: broken values are refused, non-physical ones follow the policy

struct InertiaCase {
  const char* rule;
  Eigen::Matrix3d I;
};

TEST(ModelValidation, ABrokenInertiaIsRefusedUnderEveryPolicy) {
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 2) = kNaN;
  Eigen::Matrix3d inf = Eigen::Matrix3d::Identity();
  inf(0, 0) = kInf;
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.1;
  const InertiaCase cases[] = {
      {"NaN or infinite", nan}, {"NaN or infinite", inf}, {"not symmetric", asym}};
  for (const InertiaPolicy policy :
       {InertiaPolicy::Warn, InertiaPolicy::Repair, InertiaPolicy::Strict})
    for (const InertiaCase& c : cases) {
      ModelOptions o;
      o.inertia = policy;
      LinkParameters p = valid();
      p.inertia[2] = c.I;
      EXPECT_TRUE(contains_all(model_error(p, o), {"link 3", "inertia", c.rule})) << c.rule;
      p = valid();
      p.inertia0 = c.I;
      EXPECT_TRUE(contains_all(model_error(p, o), {"base", "inertia", c.rule})) << c.rule;
    }
  // a massless body with inertia
  LinkParameters p = valid();
  p.m[1] = 0.0;
  EXPECT_TRUE(contains_all(model_error(p), {"link 2", "mass is 0 but the inertia is not"}));
}

// Non-physical link 3 (moments 0.1, 0.2, 1: I1 + I2 - I3 = -0.7) and base (-0.5, 1, 1).
TEST(ModelValidation, NonPhysicalInertiasWarnRepairOrRefuse) {
  LinkParameters p = valid();
  p.inertia[2] = Eigen::Vector3d(0.1, 0.2, 1.0).asDiagonal();
  p.inertia0 = Eigen::Vector3d(1.0, -0.5, 1.0).asDiagonal();
  p.link_names = {"a", "b", "c", "d", "e", "f"};
  // Warn (the default): loaded as given, both listed, base first
  const Model warned(p);
  ASSERT_EQ(warned.warnings().size(), 2u);
  const InertiaWarning& base = warned.warnings()[0];
  const InertiaWarning& link = warned.warnings()[1];
  EXPECT_EQ(base.body, 0);
  EXPECT_EQ(base.rule, "is not positive semi-definite");
  EXPECT_EQ(link.body, 3);
  EXPECT_EQ(link.element, "link 3 'c'");
  EXPECT_EQ(link.rule, "breaks the triangle inequality");
  EXPECT_TRUE(contains_all(link.text(), {"link 3 'c': inertia breaks the triangle inequality: ",
                                         "I1 + I2 - I3 = -0.7 kg m^2, 70 % of I3"}));
  EXPECT_FALSE(link.repaired);
  EXPECT_EQ(warned.inertia(3), p.inertia[2]);
  // Repair: the mean moment, (0.1 + 0.2 + 1) / 3 and (1 - 0.5 + 1) / 3, as MuJoCo does
  ModelOptions o;
  o.inertia = InertiaPolicy::Repair;
  const Model repaired(p, o);
  ASSERT_EQ(repaired.warnings().size(), 2u);
  EXPECT_TRUE(repaired.warnings()[1].repaired);
  EXPECT_TRUE(repaired.inertia(3).isApprox((1.3 / 3.0) * Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(repaired.inertia(0).isApprox(0.5 * Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_EQ(repaired.parameters().inertia[2], repaired.inertia(3));
  EXPECT_TRUE(contains_all(repaired.warnings()[1].text(),
                           {"; repaired: principal moments (0.1, 0.2, 1) -> (0.4333333333, "
                            "0.4333333333, 0.4333333333) kg m^2"}));
  EXPECT_TRUE(Model(repaired.parameters()).warnings().empty());
  // Strict: the first one refused, naming the rule and the numbers
  o.inertia = InertiaPolicy::Strict;
  EXPECT_TRUE(contains_all(model_error(p, o), {"base: inertia is not positive semi-definite",
                                               "I1 = -0.5 kg m^2 < 0", "strict"}));
  p.inertia0 = Eigen::Matrix3d::Identity();
  EXPECT_TRUE(contains_all(model_error(p, o), {"link 3: inertia breaks the triangle inequality",
                                               "I1 + I2 - I3 = -0.7 kg m^2"}));
}

// A point mass (zero inertia) or a rod is a legal moving link as long as what its joint moves
// has a moment about the axis; then both forward-dynamics algorithms agree. On the axis the
// mass matrix is singular, which Model refuses.
TEST(ModelValidation, PointMassLinksAreLegalOffTheirRevoluteAxis) {
  LinkParameters p = valid();
  for (int k : {2, 5}) p.inertia[k].setZero();  // links 3 and 6 (revolute, end points)
  for (int k : {1, 4}) p.inertia[k].setZero();  // links 2 and 5 (prismatic): any mass moves
  ASSERT_EQ(model_error(p), "<no ModelError>");
  const Model model(p);
  EXPECT_TRUE(model.warnings().empty());
  Data data(model);
  State s(model);
  s.q = Eigen::VectorXd::LinSpaced(model.num_q(), 0.3, -0.4);
  s.qd = Eigen::VectorXd::LinSpaced(model.num_q(), -0.2, 0.5);
  s.v_WB = Eigen::Vector3d(0.1, -0.2, 0.05);
  s.w_WB = Eigen::Vector3d(0.02, 0.03, -0.04);
  Loads loads(model);
  loads.tau = Eigen::VectorXd::LinSpaced(model.num_q(), 1.0, -2.0);
  const Eigen::VectorXd aba = forward_dynamics(model, data, s, loads);
  const Eigen::VectorXd crba = forward_dynamics_crba(model, data, s, loads);
  ASSERT_TRUE(aba.allFinite());
  EXPECT_LE((aba - crba).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + crba.cwiseAbs().maxCoeff()));
  // the same point mass moved onto the axis of joint 3 (cc(3,3) along z only)
  p.cc[{3, 3}] = Eigen::Vector3d(0.0, 0.0, p.cc[{3, 3}].norm() + 0.1);
  EXPECT_TRUE(contains_all(
      model_error(p),
      {"link 3", "what joint 3 moves", "no moment of inertia about the joint axis", "singular"}));
}

// A free base needs the system's inertia, not its own: a massless base carrying the arms loads.
TEST(ModelValidation, AFreeBaseMayBeMasslessIfTheSystemIsNot) {
  LinkParameters p = valid();
  p.m0 = 0.0;
  p.inertia0.setZero();
  EXPECT_EQ(model_error(p), "<no ModelError>");
  // an inertia without mass is refused on a free base, ignored on a fixed one (never moves)
  p.inertia0 = Eigen::Matrix3d::Identity();
  EXPECT_TRUE(contains_all(model_error(p), {"base: mass is 0 but the inertia is not"}));
  p.base = BaseType::Fixed;
  EXPECT_EQ(model_error(p), "<no ModelError>");
  // a single free point mass is not a rigid body's inertia
  LinkParameters point;
  point.m0 = 2.0;
  EXPECT_TRUE(contains_all(model_error(point), {"base",
                                                "the free-floating system's inertia is "
                                                "singular"}));
  point.m0 = 0.0;
  EXPECT_TRUE(contains_all(model_error(point), {"model", "the system has no mass"}));
}

// a lamina sits exactly on the triangle inequality (I_zz = I_xx + I_yy)
TEST(Model, LaminaInertiaIsAccepted) {
  LinkParameters p = valid();
  p.inertia[2] = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  ModelOptions strict;
  strict.inertia = InertiaPolicy::Strict;
  EXPECT_NO_THROW(Model(p, strict));
}

// ---------------------------------------------------------------------------
// vectors, end points, cc

TEST(ModelValidation, LinkVectorsMustBeFinite) {
  const char* fields[] = {"c0", "ce", "Qi", "Qe"};
  for (const char* field : fields) {
    LinkParameters p = valid();
    const std::string f = field;
    Eigen::Vector3d& v = f == "c0" ? p.c0[3] : f == "ce" ? p.ce[4] : f == "Qi" ? p.Qi[4] : p.Qe[4];
    v.y() = kNaN;
    const std::string link = f == "c0" ? "link 4" : "link 5";
    EXPECT_TRUE(contains_all(model_error(p), {link, f + " has a NaN"})) << field;
  }
}

TEST(ModelValidation, EndPointFlagMustBeZeroOrOne) {
  for (int bad : {2, -1}) {
    LinkParameters p = valid();
    p.SE[2] = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"link 3", "SE must be 0 or 1"})) << bad;
  }
}

TEST(ModelValidation, C0OnlyForLinksOnTheBase) {
  LinkParameters p = valid();
  p.c0[2] = Eigen::Vector3d(0.0, 0.1, 0.0);  // link 3 hangs on link 2
  EXPECT_TRUE(
      contains_all(model_error(p), {"link 3", "c0 is nonzero", "not attached to the base"}));
}

TEST(ModelValidation, CeAndQeOnlyWithAnEndPoint) {
  for (bool use_ce : {true, false}) {
    LinkParameters p = valid();
    (use_ce ? p.ce[1] : p.Qe[1]) = Eigen::Vector3d(0.0, 0.0, 0.2);  // link 2 has SE = 0
    EXPECT_TRUE(contains_all(model_error(p), {"link 2", "ce or Qe is nonzero", "no end point"}))
        << (use_ce ? "ce" : "Qe");
  }
}

TEST(ModelValidation, CcIndicesMustBeLinks) {
  for (auto key : {std::pair<int, int>{7, 7}, {0, 1}, {1, 0}, {2, 9}}) {
    LinkParameters p = valid();
    p.cc[key] = Eigen::Vector3d(0.1, 0.0, 0.0);
    const std::string label =
        "cc(" + std::to_string(key.first) + "," + std::to_string(key.second) + ")";
    EXPECT_TRUE(contains_all(model_error(p), {label, "out of range 1..6"})) << label;
  }
}

TEST(ModelValidation, CcEntriesMustBeFinite) {
  LinkParameters p = valid();
  p.cc[{2, 3}].x() = kNaN;
  EXPECT_TRUE(contains_all(model_error(p), {"cc(2,3)", "NaN"}));
}

TEST(ModelValidation, CcOnlyForOwnJointOrChildJoint) {
  LinkParameters p = valid();
  p.cc[{2, 5}] = Eigen::Vector3d(0.1, 0.0, 0.0);  // link 5 hangs on link 4
  EXPECT_TRUE(contains_all(model_error(p), {"cc(2,5)", "link 2 is not the parent of link 5"}));
  // a zero entry there is harmless (SpaceDyn's full cc matrix)
  p.cc[{2, 5}].setZero();
  EXPECT_NO_THROW(Model{p});
}

TEST(ModelValidation, GravityMustBeFinite) {
  for (double bad : {kNaN, kInf}) {
    LinkParameters p = valid();
    p.gravity.z() = bad;
    EXPECT_TRUE(contains_all(model_error(p), {"model", "gravity", "NaN or infinite"})) << bad;
  }
}

// ---------------------------------------------------------------------------
// derived constants

TEST(Model, TotalMassIsDerived) {
  const LinkParameters p = valid();
  const Model model(p);
  double total = p.m0;
  for (double m : p.m) total += m;
  EXPECT_DOUBLE_EQ(model.total_mass(), total);
  EXPECT_DOUBLE_EQ(model.mass(0), p.m0);
  EXPECT_DOUBLE_EQ(Model(rrc7_parameters()).total_mass(), 2626.0);
}

TEST(Model, SizesAndPerBodyConstants) {
  LinkParameters p = valid();
  p.link_names = {"a1", "a2", "a3", "b1", "b2", "c1"};
  const Model model(p);
  EXPECT_EQ(model.num_links(), 6);
  EXPECT_EQ(model.num_q(), 6);
  EXPECT_EQ(model.num_v(), 12);
  EXPECT_EQ(model.base_dofs(), 6);
  EXPECT_TRUE(model.free_base());
  EXPECT_EQ(model.body_name(0), "base");
  EXPECT_EQ(model.body_name(4), "b1");
  for (int i = 1; i <= 6; ++i) {
    const auto k = static_cast<std::size_t>(i - 1);
    EXPECT_EQ(model.parent(i), p.BB[k]);
    EXPECT_EQ(model.joint_type(i), p.J_type[k] == 'R' ? JointType::Revolute : JointType::Prismatic);
    EXPECT_EQ(model.mass(i), p.m[k]);
    EXPECT_EQ(model.inertia(i), p.inertia[k]);
    EXPECT_EQ(model.p_LJ(i), p.cc.at({i, i}));
    EXPECT_EQ(model.p_PJ(i), p.BB[k] == 0 ? p.c0[k] : p.cc.at({p.BB[k], i}));
    EXPECT_TRUE(test::near(model.R_PJ(i), rpy_to_rotation(p.Qi[k]), 0.0));
  }
  EXPECT_EQ(Model(test::two_arm_parameters(2)).body_name(3), "link3");
}

TEST(Model, BodiesAndEndPointsAreFoundByName) {
  // rrc7's names and defaults ("base", "link1", ...) and given names on a tree
  const Model rrc7(rrc7_parameters());
  for (int b = 0; b <= rrc7.num_links(); ++b) EXPECT_EQ(rrc7.body_index(rrc7.body_name(b)), b);
  LinkParameters p = test::two_arm_parameters(5);
  p.base_name = "bus";
  p.link_names = {"a1", "a2", "a3", "b1", "b2", "c1"};
  const Model tree(p);
  EXPECT_EQ(tree.body_index("bus"), 0);
  EXPECT_EQ(tree.body_index("b2"), 5);
  EXPECT_EQ(tree.endpoint_of_link(tree.body_index("b2")), 1);
  for (const char* absent : {"base", "link1", "", "B2", "b2 "})
    EXPECT_EQ(tree.body_index(absent), -1) << absent;
  // end points by their link's name: the arms end at a3, b2, c1 (end points 0, 1, 2)
  EXPECT_EQ(tree.endpoint_index("a3"), 0);
  EXPECT_EQ(tree.endpoint_index("b2"), 1);
  EXPECT_EQ(tree.endpoint_index("c1"), 2);
  for (const char* none : {"bus", "a1", "a2", "b1", "", "link3", "C1"})
    EXPECT_EQ(tree.endpoint_index(none), -1) << none;
  ASSERT_EQ(rrc7.num_endpoints(), 1);
  EXPECT_EQ(rrc7.endpoint_index("link7"), 0);
  EXPECT_EQ(rrc7.endpoint_index("link6"), -1);
}

// SpaceDyn j_num: end points numbered by link, each with its chain from the base
TEST(Model, EndPointChainsOnATree) {
  const LinkParameters p = valid();
  const Model model(p);
  ASSERT_EQ(model.num_endpoints(), 3);
  const std::vector<int> links = {3, 5, 6};
  const std::vector<std::vector<int>> chains = {{1, 2, 3}, {4, 5}, {1, 6}};
  for (std::size_t k = 0; k < 3; ++k) {
    const EndPoint& e = model.endpoints()[k];
    EXPECT_EQ(e.link, links[k]);
    EXPECT_EQ(e.chain, chains[k]);
    EXPECT_EQ(e.p_LE, p.ce[static_cast<std::size_t>(links[k] - 1)]);
    EXPECT_TRUE(
        test::near(e.R_LE, rpy_to_rotation(p.Qe[static_cast<std::size_t>(links[k] - 1)]), 0.0));
    EXPECT_EQ(model.endpoint_of_link(links[k]), static_cast<int>(k));
  }
  for (int b : {0, 1, 2, 4}) EXPECT_EQ(model.endpoint_of_link(b), -1);
}

TEST(Model, MissingCcEntriesAreZero) {
  LinkParameters p = valid();
  p.cc.erase({2, 3});
  p.cc.erase({5, 5});
  const Model model(p);
  EXPECT_TRUE(model.p_PJ(3).isZero(0.0));
  EXPECT_TRUE(model.p_LJ(5).isZero(0.0));
}

TEST(Model, FixedBaseWithZeroMassIsAccepted) {
  LinkParameters p = valid();
  p.base = BaseType::Fixed;
  p.m0 = 0.0;
  p.inertia0.setZero();
  const Model model(p);
  EXPECT_FALSE(model.free_base());
  EXPECT_EQ(model.num_v(), 6);
  EXPECT_EQ(model.base_dofs(), 0);
  double links = 0.0;
  for (double m : p.m) links += m;
  EXPECT_DOUBLE_EQ(model.total_mass(), links);
}

TEST(Model, SingleRigidBodyWithoutLinksIsAccepted) {
  LinkParameters p;
  p.m0 = 1.0;
  p.inertia0 = Eigen::Matrix3d::Identity();
  const Model model(p);
  EXPECT_EQ(model.num_q(), 0);
  EXPECT_EQ(model.num_v(), 6);
  EXPECT_EQ(model.num_endpoints(), 0);
}

}  // namespace
}  // namespace spacedyn
