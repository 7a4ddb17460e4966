#pragma once
// Assembly files: a free-flying robot described as a bus and the models mounted on it (JSON;
// the format and an example: docs/composition.md).
#include <string>
#include <vector>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// The robot an assembly file describes.
struct Assembly {
  LinkParameters parameters;  ///< passes Model's validation (with the policy it was read with)
  std::string source;         ///< the assembly file
  /// What was put where, one sentence per part, e.g.
  /// "mounted arm6.urdf with prefix \"left_\" on \"bus\": links 1-6".
  std::vector<std::string> notes;
  /// Non-physical inertias (InertiaPolicy Warn or Repair): each part's own (its file as the
  /// source), then the bodies that parts were merged into (the assembly file as the source).
  std::vector<InertiaWarning> warnings;
};

/// Parses an assembly (JSON text); part model paths are relative to `directory` (empty: the
/// working directory). Every URDF part is read with `inertia`, and the result is checked by
/// Model with it. Throws ModelError with one line "<source>: <field>: <rule>" for the file's
/// content or a part that does not load ("<source>: arms[1].model: <the part's error>"),
/// InputError when a part cannot be read.
Assembly assembly_from_json(const std::string& text, const std::string& source,
                            const std::string& directory,
                            InertiaPolicy inertia = InertiaPolicy::Warn);

/// Reads assembly_from_json from a file; part paths are relative to the file's directory.
/// Throws InputError naming the path when it cannot be read (only regular files of at most
/// 256 MiB are read), else as assembly_from_json.
Assembly read_assembly_file(const std::string& path, InertiaPolicy inertia = InertiaPolicy::Warn);

}  // namespace spacedyn
