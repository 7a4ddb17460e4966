#pragma once
// JSON link-parameter files: the `model` object of SpaceDyn reference files.
#include <string>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// Parses a JSON model: either a bare model object or an object holding it
/// under "model" (a wrapper such as a reference case file; its other keys are
/// not read).
///
/// Model fields (all required): num_q, BB (1-based parents, 0 = base), J_type
/// (string of n 'R'/'P'), SE (n flags 0/1), m0, inertia0 (3 rows of 3), m (n),
/// inertia (n 3x3), c0, ce, Qi, Qe (n 3-vectors each), cc (list of
/// {"i", "j", "v"} with 1-based links; missing entries are zero). Optional:
/// name, base ("free" or "fixed", default free), gravity (3-vector; if absent
/// a wrapper's top-level "gravity" is used, else zero), link_names (n
/// strings), base_name. Keys starting with "_comment" are ignored anywhere;
/// any other unknown key or a duplicate key is an error.
///
/// Only syntax, shapes and finiteness are checked here; physical rules
/// (masses, inertias, BB[i] < i, ...) are the Model constructor's. `source`
/// names the input in error messages. Throws ModelError with one line
/// "<source>: <field>: <rule>", e.g.
/// "arm.json: inertia[3] (link 4): wrong size: expected 3 rows ...", or
/// "<source>: invalid JSON at byte N: ..." for a syntax error.
LinkParameters link_parameters_from_json(const std::string& text, const std::string& source);

/// Reads link_parameters_from_json from a file (the path is the source).
/// Throws InputError naming the path if it cannot be read (only regular files of at most
/// 256 MiB are read), ModelError otherwise.
LinkParameters read_link_parameters(const std::string& path);

/// Serialises parameters as a bare model object with full round-trip
/// precision, in a fixed key order, one per-link element per line. name,
/// base, gravity, base_name and link_names are written only when not default.
/// cc holds every (i, i) and (BB[j], j) (zero if absent from the map) plus any
/// other entry of the map, sorted by (i, j). Throws ModelError on a non-finite
/// value or a string that is not UTF-8.
std::string link_parameters_to_json(const LinkParameters& parameters);

/// Writes link_parameters_to_json to a file atomically (a temporary in the same directory,
/// fsynced, renamed over `path`); throws OutputError naming the path on I/O failure, leaving
/// an existing file unchanged.
void write_link_parameters(const LinkParameters& parameters, const std::string& path);

}  // namespace spacedyn
