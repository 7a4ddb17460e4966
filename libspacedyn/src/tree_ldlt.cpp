// The tree of HH's generalized coordinates for Featherstone's LTDL (tree_ldlt.hpp), built once
// with the model.
#include "tree_ldlt.hpp"

namespace spacedyn::detail {

TreeLdltPattern tree_ldlt_pattern(const Model& model) {
  const int nb = model.base_dofs();
  TreeLdltPattern t;
  t.nv = model.num_v();
  t.lambda.assign(static_cast<std::size_t>(t.nv), -1);
  for (int k = 1; k < nb; ++k) t.lambda[k] = k - 1;
  for (int b = 1; b <= model.num_links(); ++b) {
    const int p = model.parent(b);
    t.lambda[nb + b - 1] = p == 0 ? nb - 1 : nb + p - 1;
  }
  t.run_begin.push_back(0);
  for (int k = 0; k < t.nv; ++k) {
    for (int j = k; j != -1;) {
      const int hi = j;
      while (t.lambda[j] == j - 1 && j > 0) --j;  // (lambda(0) = -1 ends a run at 0)
      t.run_lo.push_back(j);
      t.run_hi.push_back(hi);
      j = t.lambda[j];
    }
    t.run_begin.push_back(static_cast<int>(t.run_lo.size()));
  }
  return t;
}

}  // namespace spacedyn::detail
