// A program linked against an installed spacedyn: loads a model (the built-in rrc7, compared
// with the installed models/rrc7.json; or a JSON link-parameter file given as the argument),
// computes the system inertia HH, the generalized Jacobian J_GJ and one step of the SC
// pseudoinverse controller (Eq. 14), and checks each against an identity it must satisfy. Exit
// status 0 if all hold.
#include <cmath>
#include <iostream>
#include <spacedyn/spacedyn.hpp>
#include <string>

int main(int argc, char** argv) {
  using namespace spacedyn;
  try {
    // The model: built in, or read from a file (throws ModelError/InputError on bad input).
    const std::string source = argc > 1 ? argv[1] : "rrc7";
    const Model model(argc > 1 ? read_link_parameters(argv[1]) : rrc7_parameters());
    Data data(model);  // workspace, sized once for this model
    State state(model);
    state.q = model.num_q() == 7 ? rrc7_q_init1() : Eigen::VectorXd::Constant(model.num_q(), 0.3);
    std::cout << "spacedyn " << SPACEDYN_VERSION_STRING << ", model " << source << ": "
              << model.num_q() << " joints, total mass " << model.total_mass() << " kg\n";

    // HH, (6+n) x (6+n) on (v0, w0, qd), inertial frame: symmetric positive definite.
    const Eigen::MatrixXd HH = inertia_matrix(model, data, state);
    const double asymmetry = (HH - HH.transpose()).norm() / HH.norm();
    const bool hh_ok = asymmetry < 1e-12 && HH.llt().info() == Eigen::Success;
    std::cout << "HH: " << HH.rows() << " x " << HH.cols() << ", trace " << HH.trace()
              << (hh_ok ? ", symmetric positive definite\n"
                        : ", NOT symmetric positive definite\n");

    // The installed model file of rrc7 describes the same robot as the built-in model.
    bool file_ok = true;
    if (argc == 1) {
      const std::string path = std::string(SPACEDYN_MODELS_DIR) + "/rrc7.json";
      const Model from_file(read_link_parameters(path));
      Data file_data(from_file);
      const double difference =
          (inertia_matrix(from_file, file_data, state) - HH).norm() / HH.norm();
      file_ok = difference < 1e-12;
      std::cout << path << ": |HH(file) - HH(built in)| / |HH| = " << difference << "\n";
    }

    // J_GJ (6 x n, end point 0): with zero momentum the end-point twist is J_GJ qd. Check it
    // against the twist of the kinematics with the base twist from momentum conservation.
    const Matrix6Xd J_GJ = generalized_jacobian(model, data, state, 0);
    state.qd = Eigen::VectorXd::LinSpaced(model.num_q(), 0.1, -0.1);
    Vector6d base_twist =
        -data.H_b.llt().solve(data.H_bm * state.qd);  // (v0; w0) = -H_b^-1 H_bm qd
    state.v_WB = base_twist.head<3>();
    state.w_WB = base_twist.tail<3>();
    forward_velocities(model, data, state);
    const int link = model.endpoints()[0].link;
    const Eigen::Vector3d p_LE_W = data.R_WL[link] * model.endpoints()[0].p_LE;
    Vector6d twist;
    twist << data.v_WL[link] + data.w_WL[link].cross(p_LE_W), data.w_WL[link];
    const double gj_error = (J_GJ * state.qd - twist).norm() / twist.norm();
    std::cout << "J_GJ: 6 x " << J_GJ.cols()
              << ", |J_GJ qd - end-point twist| / |twist| = " << gj_error << "\n";

    // One controller step, SC pseudoinverse (Eq. 14): qd = l J' adj(J J') S, so that
    // J_GJ qd = l det(J J') S exactly, also at a singularity.
    ControllerOptions options;
    options.law = ControlLaw::ScPseudoinverse;
    ControllerData cdata(model);
    Command command;
    command.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0,
        0.0;  // unit screw, inertial
    command.l = 3.0;
    Eigen::VectorXd qd(model.num_q());
    const ControlStatus status = joint_rates(model, data, cdata, state, command, options, qd);
    const Vector6d expected = command.l * status.det_JJt * command.S;
    const double sc_error = (J_GJ * qd - expected).norm() / expected.norm();
    std::cout << "SC step: det(J J') = " << status.det_JJt
              << ", |J_GJ qd - l det(J J') S| / |l det(J J') S| = " << sc_error << "\n";

    const bool ok = hh_ok && file_ok && gj_error < 1e-9 && status.ok() && sc_error < 1e-9;
    std::cout << (ok ? "consumer: all checks passed\n" : "consumer: CHECK FAILED\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: error: " << e.what() << "\n";
    return 2;
  }
}
