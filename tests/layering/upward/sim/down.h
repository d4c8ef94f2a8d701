// SPDX-License-Identifier: MIT
// Fixture of the layering check (not compiled): sim/ including core/ points down.
#pragma once
#include "quadcert/core/upward.h"
