// SPDX-License-Identifier: MIT
#include <unistd.h>

#include "cli/commands.h"

namespace qc::cli {

bool show_progress() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace qc::cli
