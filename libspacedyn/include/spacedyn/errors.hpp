#pragma once
// Exceptions thrown at load/build time. The hot path never throws.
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
/// not finite.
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
