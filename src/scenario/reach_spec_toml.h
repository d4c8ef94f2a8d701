// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The specification file of `quadcert reach --spec FILE` (reach/arch_quad.h's
/// ReachRequirement list): one `[[requirement]]` table per requirement, all of which must hold
/// (joined by "and"). Keys of a requirement:
///   name    a string (default "requirement-N", N from 1)
///   output  a state: x1..x12, or north, east, height, u, v, w, roll, pitch, yaw, p, q, r
///   above   the state must stay above this (strictly)   } at least one of the two
///   below   the state must stay below this (strictly)   }
///   from_s, to_s  the time window [s] (default the whole horizon), or
///   at_s          one instant [s] instead (the end of a flowpipe step)
/// Unknown keys, wrong types and unknown outputs are errors at "<file>:<line>:<column>"; the
/// ranges (checked with the run's settings by ArchQuadReachOptions::validate) are reported at
/// the place that set the key (spec_range_error).

#include <string>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/reach/arch_quad.h"
#include "quadcert/scenario/toml_reader.h"

namespace qc {

/// A specification read from a file, with the place each key was set.
struct ReachSpecFile {
  std::vector<ReachRequirement> requirements;
  TomlOrigins origins;  ///< "requirement[i].key" -> "<file>:<line>:<column>"
  std::string source;
};

/// Reads the TOML text of a specification (`source` names it in messages). Throws InvalidInput.
ReachSpecFile parse_reach_spec(const std::string& text, const std::string& source);

/// Reads the file at `path`. Throws InvalidInput (cannot be read, or parse_reach_spec's).
ReachSpecFile load_reach_spec(const std::string& path);

/// The range error `e` of ArchQuadReachOptions::validate ("requirement[i].key = value: ...")
/// at the place the spec set that key.
InvalidInput spec_range_error(const InvalidInput& e, const ReachSpecFile& spec);

}  // namespace qc
