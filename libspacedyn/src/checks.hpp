#pragma once
// Internal: the API precondition checks every public algorithm runs at entry (Data made for
// this Model, state, acceleration and load sizes, end-point and link indices, out-argument
// sizes). A violation throws InputError "<function>: <argument> <what>, <the model's size>";
// the message is built only then, out of line (checks.cpp), so the checks allocate nothing
// and cost a few compares on the success path.
#include <Eigen/Core>
#include <string>

#include "compiler.hpp"
#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// `text` as a message shows it: quoted, control characters and bytes >= 0x80 as \xNN, at most
/// 64 bytes
std::string quoted(const std::string& text);

// the failure paths (checks.cpp, cold, out of line): each builds its message and throws
[[noreturn]] SPACEDYN_COLD void fail_foreign(const char* function, const char* argument);
[[noreturn]] SPACEDYN_COLD void fail_entries(const char* function, const char* argument,
                                             Eigen::Index got, Eigen::Index want, const char* unit);
[[noreturn]] SPACEDYN_COLD void fail_columns(const char* function, const char* argument,
                                             Eigen::Index got, Eigen::Index want, const char* unit);
/// link wrenches with a NaN or infinite entry: names the first such column (body)
[[noreturn]] SPACEDYN_COLD void fail_link_wrench_value(const char* function, const char* argument,
                                                       const Eigen::Ref<const Matrix6Xd>& wrench_L);
[[noreturn]] SPACEDYN_COLD void fail_endpoint(const char* function, long long k, int count);
[[noreturn]] SPACEDYN_COLD void fail_link(const char* function, long long b, int n);
[[noreturn]] SPACEDYN_COLD void fail_frame(const char* function, int f, int num_frames);
/// check_call's failure: finds the argument that is wrong and throws
[[noreturn]] SPACEDYN_COLD void fail_call(const char* function, const Model& model,
                                          const Data& data, const State& state);

/// `data` was made for `model` (or a copy of it).
inline void check_data(const char* function, const Model& model, const Data& data) {
  if (SPACEDYN_UNLIKELY(data.model_id != model.id())) fail_foreign(function, "data");
}

/// state.q and state.qd have num_q entries.
inline void check_state_sizes(const char* function, const Model& model, const State& state) {
  const Eigen::Index n = model.num_q();
  if (SPACEDYN_UNLIKELY(state.q.size() != n))
    fail_entries(function, "state.q", state.q.size(), n, "joint");
  if (SPACEDYN_UNLIKELY(state.qd.size() != n))
    fail_entries(function, "state.qd", state.qd.size(), n, "joint");
}

/// A model without mimic joints (the reference algorithms take one coordinate per joint).
[[noreturn]] SPACEDYN_COLD void fail_mimic(const char* function);
inline void check_no_mimic(const char* function, const Model& model) {
  if (SPACEDYN_UNLIKELY(model.has_mimic())) fail_mimic(function);
}

/// The checks of every algorithm that takes (model, data, state): one branch on the success
/// path (the conditions or-ed without short-circuit).
inline void check_call(const char* function, const Model& model, const Data& data,
                       const State& state) {
  const Eigen::Index n = model.num_q();
  // one branch: the three conditions or-ed as integers (no short-circuit jumps)
  if (SPACEDYN_UNLIKELY(static_cast<int>(data.model_id != model.id()) |
                        static_cast<int>(state.q.size() != n) |
                        static_cast<int>(state.qd.size() != n)))
    fail_call(function, model, data, state);
}

/// A joint-space vector (rates, efforts) of num_q entries.
inline void check_joint_vector(const char* function, const char* argument, const Model& model,
                               Eigen::Index size) {
  if (SPACEDYN_UNLIKELY(size != model.num_q()))
    fail_entries(function, argument, size, model.num_q(), "joint");
}

/// A generalized acceleration (or velocity) of num_v entries.
inline void check_generalized(const char* function, const char* argument, const Model& model,
                              Eigen::Index size) {
  if (SPACEDYN_UNLIKELY(size != model.num_v()))
    fail_entries(function, argument, size, model.num_v(), "generalized velocity");
}

/// End-point wrenches: 6 x num_endpoints (or 6 x 0, none, where `none_ok`).
inline void check_wrenches(const char* function, const char* argument, const Model& model,
                           Eigen::Index columns, bool none_ok) {
  if (SPACEDYN_UNLIKELY(columns != model.num_endpoints() && !(none_ok && columns == 0)))
    fail_columns(function, argument, columns, model.num_endpoints(), "end point");
}

/// Link wrenches: 6 x (num_links + 1) with finite entries, or 6 x 0 (none). Unlike the other
/// loads their values are checked too (they are usually computed every step by a contact or
/// environment model); the scan runs only when there are columns.
inline void check_link_wrenches(const char* function, const char* argument, const Model& model,
                                const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  const Eigen::Index columns = wrench_L.cols();
  if (columns == 0) return;
  if (SPACEDYN_UNLIKELY(columns != model.num_links() + 1))
    fail_columns(function, argument, columns, model.num_links() + 1, "body");
  if (SPACEDYN_UNLIKELY(!wrench_L.allFinite()))
    fail_link_wrench_value(function, argument, wrench_L);
}

/// loads.tau has num_q entries, loads.wrench_E num_endpoints columns, loads.wrench_L as
/// check_link_wrenches.
inline void check_loads_sizes(const char* function, const Model& model, const Loads& loads) {
  if (SPACEDYN_UNLIKELY(loads.tau.size() != model.num_q()))
    fail_entries(function, "loads.tau", loads.tau.size(), model.num_q(), "joint");
  check_wrenches(function, "loads.wrench_E", model, loads.wrench_E.cols(), false);
  check_link_wrenches(function, "loads.wrench_L", model, loads.wrench_L);
}

/// End point k in [0, num_endpoints).
inline void check_endpoint(const char* function, const Model& model, int k) {
  if (SPACEDYN_UNLIKELY(k < 0 || k >= model.num_endpoints()))
    fail_endpoint(function, k, model.num_endpoints());
}

/// Named frame f in [0, num_frames).
inline void check_frame(const char* function, const Model& model, int f) {
  if (SPACEDYN_UNLIKELY(f < 0 || f >= model.num_frames()))
    fail_frame(function, f, model.num_frames());
}

/// Link b in [1, n].
inline void check_link(const char* function, const Model& model, int b) {
  if (SPACEDYN_UNLIKELY(b < 1 || b > model.num_links())) fail_link(function, b, model.num_links());
}

/// An out-argument with `want` columns (one per joint).
inline void check_out_columns(const char* function, const char* argument, Eigen::Index got,
                              Eigen::Index want) {
  if (SPACEDYN_UNLIKELY(got != want)) fail_columns(function, argument, got, want, "joint");
}

}  // namespace spacedyn::detail
