#pragma once
// Exceptions thrown at load/build time and by the API precondition checks. A valid call on
// the hot path never throws (and the checks allocate nothing unless they fail).
#include <stdexcept>
#include <string>

namespace spacedyn {

/// A model (link parameters, model file) breaks a rule. The message names the
/// file or link and the rule, e.g. "link 3: inertia is not positive definite".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input values (a state, a load set, a case file) have the wrong size or are
/// not finite. Also the one exception type of every API precondition violation: every public
/// algorithm checks at entry that `Data` was made for this `Model` (Data::model_id), that
/// state.q and state.qd have num_q entries, accelerations num_v, loads.tau num_q and
/// loads.wrench_E num_endpoints columns, loads.wrench_L (or inverse_dynamics' wrench_L)
/// num_links + 1 or 0 columns with finite entries, that end-point and link indices are in range and
/// out-arguments have the documented size; rk4_step also checks dt and the finiteness of its
/// result. The message names the function, the argument and the sizes, e.g.
/// "generalized_jacobian: end point 3 out of range (model has 1 end point)" or
/// "inertia_matrix: state.qd has 6 entries, model has 7 joints". (The controllers do not throw:
/// they return ControlCode::BadArgument instead.)
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file could not be written (no space, no permission, a closed pipe). The message
/// names the file and the reason; a regular file being replaced is left as it was.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace spacedyn
